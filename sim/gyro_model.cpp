// SPDX-License-Identifier: Apache-2.0
// The gyro's error processes: see gyro_model.h.
#include "gyro_model.h"

#include <cmath>

namespace nsfpga {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kSecondsPerHour = 3600.0;
}  // namespace

double earth_rate_deg_h() { return kEarthRateRadS * 180.0 / kPi * kSecondsPerHour; }

uint64_t stream_seed(uint64_t seed, uint64_t stream) {
    // splitmix64 (Steele, Lea, Flood 2014) of the seed advanced by `stream` golden gammas
    uint64_t z = seed + (stream + 1) * 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

double white_sample_sigma(double arw, double window_s, int window_samples) {
    return arw * 60.0 / std::sqrt(window_s) * std::sqrt(static_cast<double>(window_samples));
}

double FlickerNoise::process_variance(double b, double ratio) {
    return b * b * std::log(ratio) / kPi;
}

FlickerNoise::FlickerNoise(double b, double t_min_s, double t_max_s, double ratio,
                           uint64_t seed)
    : gauss_(seed) {
    if (b == 0.0) return;
    q_ = process_variance(b, ratio);
    const double sd = std::sqrt(q_);
    for (double tau = t_min_s; tau <= t_max_s * std::pow(ratio, 0.01); tau *= ratio) {
        tau_.push_back(tau);
        x_.push_back(sd * gauss_());  // stationary start
    }
    decay_.assign(tau_.size(), 0.0);
    kick_.assign(tau_.size(), 0.0);
    for (const double x : x_) sum_ += x;
}

double FlickerNoise::advance(double dt_s) {
    if (tau_.empty() || !(dt_s > 0.0)) return sum_;
    if (dt_s != dt_) {
        dt_ = dt_s;
        for (size_t k = 0; k < tau_.size(); ++k) {
            decay_[k] = std::exp(-dt_s / tau_[k]);
            kick_[k] = std::sqrt(q_ * -std::expm1(-2.0 * dt_s / tau_[k]));
        }
    }
    sum_ = 0.0;
    for (size_t k = 0; k < tau_.size(); ++k) {
        x_[k] = x_[k] * decay_[k] + kick_[k] * gauss_();
        sum_ += x_[k];
    }
    return sum_;
}

double RateRandomWalk::advance(double dt_s) {
    if (k_ == 0.0 || !(dt_s > 0.0)) return b_;
    b_ += k_ * std::sqrt(dt_s / kSecondsPerHour) * gauss_();
    return b_;
}

double drift_rate(double d_per_h, double t_s) { return d_per_h * t_s / kSecondsPerHour; }

double warmup_rate(double w, double tau_s, double t_s) {
    if (w == 0.0 || !(tau_s > 0.0)) return 0.0;
    return w * std::exp(-t_s / tau_s);
}

double ring_rate(double r, double f_hz, double tau_s, double t_since_stop_s) {
    if (r == 0.0 || !(tau_s > 0.0) || t_since_stop_s < 0.0) return 0.0;
    return r * std::exp(-t_since_stop_s / tau_s) * std::sin(2.0 * kPi * f_hz * t_since_stop_s);
}

GyroErrors::GyroErrors(const GyroErrorConfig& cfg)
    : cfg_(cfg),
      on_(cfg.bias_instability != 0.0 || cfg.rrw != 0.0 || cfg.drift_per_h != 0.0 ||
          (cfg.warmup != 0.0 && cfg.warmup_tau_s > 0.0)) {
    if (cfg.bias_instability != 0.0)
        flicker_ = FlickerNoise(cfg.bias_instability, cfg.flicker_t_min_s, cfg.flicker_t_max_s,
                                cfg.flicker_ratio, stream_seed(cfg.seed, kStreamFlicker));
    if (cfg.rrw != 0.0) rrw_ = RateRandomWalk(cfg.rrw, stream_seed(cfg.seed, kStreamRateRandomWalk));
}

double GyroErrors::rate(double t_s) {
    if (!on_) return 0.0;
    if (t_s > t_) {
        const double dt = t_s - t_;
        flicker_.advance(dt);
        rrw_.advance(dt);
        t_ = t_s;
    }
    return flicker_.value() + rrw_.value() + drift_rate(cfg_.drift_per_h, t_) +
           warmup_rate(cfg_.warmup, cfg_.warmup_tau_s, t_);
}

}  // namespace nsfpga
