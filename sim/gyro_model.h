// SPDX-License-Identifier: Apache-2.0
// The gyro's error processes, each generated on its own, in the instrument's own time (the
// plant evaluates them at its instrument time t, plant.h; docs/scenarios.md has the models,
// their Allan deviations and the sign conventions). Rates are in the unit of their
// parameter (the plant uses deg/h and multiplies by the scale factor).
//
//   white      each sample N(0, s^2), s = N 60 / sqrt(window_s) sqrt(window_samples) for an
//              angle random walk N [deg/sqrt(h)]: a window mean of window_samples samples has
//              sigma N / sqrt(window_s / 3600 h), so sigma_A(tau) = N / sqrt(tau_h)
//   flicker    bias instability B: the sum of M first-order Gauss-Markov processes with
//              log-spaced time constants T_k = t_min r^k (k = 0 .. M-1, T_k <= t_max r^0.01),
//              each of variance q = B^2 ln(r) / pi, updated exactly over any step dt:
//              x <- x e^(-dt/T) + sqrt(q (1 - e^(-2 dt/T))) w, started stationary
//              (x ~ N(0, q)). The sum's one-sided PSD is q / (f ln r) = B^2 / (pi f) inside
//              the band, so sigma_A(tau) = sqrt(2 ln 2 / pi) B = 0.664 B there
//   rate random walk K [unit/sqrt(h)]: b <- b + K sqrt(dt_h) w from b(0) = 0;
//              sigma_A(tau) = K sqrt(tau_h / 3)
//   drift      D [unit/h]: D t_h;  sigma_A(tau) = D tau_h / sqrt(2)
//   warm-up    W e^(-t / tau_w) from power-on (t = 0)
//   ringing    R e^(-t_s / tau_r) sin(2 pi f t_s), t_s >= 0 the time since the last stop
//
// Every random process draws from its own stream, std::mt19937_64 seeded with
// stream_seed(seed, stream): a process that is off draws nothing, so switching one on
// never changes the numbers of another.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace nsfpga {

constexpr double kEarthRateRadS = 7.292115e-5;  // Omega, the Earth's rotation rate
double earth_rate_deg_h();                      // Omega in deg/h (15.041)

// The random streams of the plant: 0 is the legacy one (white noise and the stepper's
// per-pulse error, std::mt19937_64(seed) itself); the others are seeded with
// stream_seed(seed, k).
enum Stream : uint64_t {
    kStreamFlicker = 1,
    kStreamRateRandomWalk = 2,
    kStreamIndexError = 3,
    kStreamTest = 4,  // the generator test driver's white noise
};

// splitmix64 of (seed, stream): a seed for an independent std::mt19937_64 per stream.
uint64_t stream_seed(uint64_t seed, uint64_t stream);

// One random stream of standard normal numbers.
class Gauss {
public:
    explicit Gauss(uint64_t seed = 0) : rng_(seed) {}
    double operator()() { return normal_(rng_); }

private:
    std::mt19937_64 rng_;
    std::normal_distribution<double> normal_{0.0, 1.0};
};

// The white-noise sigma of one sample for an angle random walk `arw` [unit/sqrt(h)] when
// `window_samples` samples make a window of `window_s` seconds.
double white_sample_sigma(double arw, double window_s, int window_samples);

// Flicker noise of bias instability b (Allan floor 0.664 b) over the band t_min_s .. t_max_s.
class FlickerNoise {
public:
    FlickerNoise() = default;  // off: value 0, draws nothing
    FlickerNoise(double b, double t_min_s, double t_max_s, double ratio, uint64_t seed);

    static double process_variance(double b, double ratio);

    bool on() const { return !tau_.empty(); }
    double value() const { return sum_; }
    // Advance the processes by dt_s >= 0 seconds (dt_s == 0: nothing changes, no draw).
    double advance(double dt_s);
    const std::vector<double>& time_constants() const { return tau_; }

private:
    std::vector<double> tau_, x_, decay_, kick_;
    double q_ = 0.0;
    double dt_ = -1.0;  // the step decay_ and kick_ were computed for
    double sum_ = 0.0;
    Gauss gauss_;
};

// Rate random walk of k [unit/sqrt(h)], from 0 at t = 0.
class RateRandomWalk {
public:
    RateRandomWalk() = default;  // off
    RateRandomWalk(double k, uint64_t seed) : k_(k), gauss_(seed) {}

    bool on() const { return k_ != 0.0; }
    double value() const { return b_; }
    double advance(double dt_s);

private:
    double k_ = 0.0;
    double b_ = 0.0;
    Gauss gauss_;
};

double drift_rate(double d_per_h, double t_s);
double warmup_rate(double w, double tau_s, double t_s);
double ring_rate(double r, double f_hz, double tau_s, double t_since_stop_s);

// The slow part of the gyro's rate error (flicker, rate random walk, drift, warm-up),
// evaluated at increasing instrument times.
struct GyroErrorConfig {
    double bias_instability = 0.0;  // B
    double flicker_t_min_s = 0.05;
    double flicker_t_max_s = 1.0e7;
    double flicker_ratio = 3.1622776601683795;  // sqrt(10): two processes a decade
    double rrw = 0.0;                // K
    double drift_per_h = 0.0;        // D
    double warmup = 0.0;             // W
    double warmup_tau_s = 0.0;       // tau_w (> 0 when W != 0)
    uint64_t seed = 1;
};

class GyroErrors {
public:
    GyroErrors() = default;
    explicit GyroErrors(const GyroErrorConfig& cfg);

    bool on() const { return on_; }
    // The rate error at instrument time t_s (t_s never decreases between calls; an
    // earlier t_s is taken as the last one).
    double rate(double t_s);
    const FlickerNoise& flicker() const { return flicker_; }

private:
    GyroErrorConfig cfg_;
    bool on_ = false;
    double t_ = 0.0;
    FlickerNoise flicker_;
    RateRandomWalk rrw_;
};

}  // namespace nsfpga
