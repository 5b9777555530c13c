#pragma once
// Failure of a specimen under a platen or punch closing at a constant speed (the diametral and
// unconfined compression tests): the force, smoothed over a short closure, has passed its peak
// and fallen to a fraction of it. Failure is looked for only once the loading has closed a
// minimum distance past first contact, so that the rattle of the first touches is not taken for
// a failure. The tensile test arms it on the force instead: a compact pulled straight from the
// press first springs back (the pull negative, with a blip of either sign as the glue takes
// hold), and a blip is not a first pull.
#include <algorithm>

#include "core/binary_stream.hpp"

namespace tamp::process {

class FailureDetector {
public:
  // When failure is first looked for: `arming` of closure past the first contact (the platens'
  // tests), or past the start of the stretch over which the smoothed force has stayed positive
  // (the tensile test: each fall to zero or below before a failure starts the stretch anew, and
  // the peak is then the highest force of the stretches).
  enum class Arming { first_contact, positive_force };

  // smoothing: the closure over which the force is smoothed [m]; arming: the closure before
  // failure is looked for [m]; end_fraction: failure at this fraction of the peak.
  FailureDetector(double smoothing = 0.0, double arming = 0.0, double end_fraction = 0.5,
                  Arming mode = Arming::first_contact)
      : smoothing_(smoothing), arming_(arming), end_fraction_(end_fraction), mode_(mode) {}

  // One step: the force [N], the closure so far [m], whether anything touches the loading
  // surfaces, and the closure of this step [m]. Returns true at failure.
  bool update(double force, double closure, bool touching, double step_closure) {
    const double weight = smoothing_ > 0 ? std::min(1.0, step_closure / smoothing_) : 1.0;
    smoothed_ += (force - smoothed_) * weight;
    if (first_contact_ < 0 && touching) first_contact_ = closure;
    if (mode_ == Arming::positive_force) {
      if (!(smoothed_ > 0.0)) {
        positive_since_ = -1.0;
      } else if (positive_since_ < 0) {
        positive_since_ = closure;
      }
    }
    if (smoothed_ > peak_) {
      peak_ = smoothed_;
      closure_at_peak_ = closure;
    }
    const double from = mode_ == Arming::positive_force ? positive_since_ : first_contact_;
    const bool armed = from >= 0 && closure - from >= arming_;
    return armed && peak_ > 0 && smoothed_ <= end_fraction_ * peak_;
  }

  double peak() const noexcept { return peak_; }
  // Closure from first contact to the peak [m] (0 before any contact).
  double closure_to_peak() const noexcept {
    return first_contact_ >= 0 ? closure_at_peak_ - first_contact_ : 0.0;
  }

  void save(BinaryWriter& out) const {
    out.put(smoothed_), out.put(peak_), out.put(closure_at_peak_), out.put(first_contact_);
    out.put(positive_since_);
  }
  void load(BinaryReader& in) {
    in.get(smoothed_), in.get(peak_), in.get(closure_at_peak_), in.get(first_contact_);
    in.get(positive_since_);
  }

private:
  double smoothing_, arming_, end_fraction_;
  Arming mode_;
  double smoothed_ = 0.0, peak_ = 0.0, closure_at_peak_ = 0.0, first_contact_ = -1.0;
  double positive_since_ = -1.0;
};

} // namespace tamp::process
