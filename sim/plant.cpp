// The instrument around the FPGA: see plant.h.
#include "plant.h"

#include <algorithm>
#include <cmath>

namespace nsfpga {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kPaperAmplitudeV = 3.23;  // the paper scenario's amplitude at 45 deg
constexpr double kPaperLatitudeDeg = 45.0;

int64_t floor_mod(int64_t a, int64_t m) {
    const int64_t r = a % m;
    return r < 0 ? r + m : r;
}
}  // namespace

double default_amplitude_v(double latitude_deg) {
    return kPaperAmplitudeV * std::cos(latitude_deg * kPi / 180.0)
           / std::cos(kPaperLatitudeDeg * kPi / 180.0);
}

Plant::Plant(const PlantConfig& cfg)
    : cfg_(cfg),
      amplitude_v_(cfg.amplitude_v >= 0.0 ? cfg.amplitude_v
                                          : default_amplitude_v(cfg.latitude_deg)),
      psi_rad_(cfg.heading_deg * kPi / 180.0),
      rad_per_count_(2.0 * kPi / static_cast<double>(cfg.cpr)),
      sample_sigma_v_(cfg.noise_mv * 1e-3 * std::sqrt(static_cast<double>(cfg.window_samples))),
      max_rate_(1.0 / static_cast<double>(cfg.clks_per_count)),
      rng_(cfg.seed),
      commanded_(cfg.start_count),
      angle_(cfg.start_count),
      phase_(cfg.adc_period_clks - 1) {
    update_encoder();
    convert();
}

void Plant::update_encoder() {
    const int64_t pos = static_cast<int64_t>(std::floor(angle_));
    count_ = floor_mod(pos, cfg_.cpr);
    // Quadrature phase from the unwrapped position: identical to count mod 4 when CPR is a
    // multiple of 4 (a 4x-decoded encoder), and never an illegal jump at the wrap otherwise.
    const int64_t q = floor_mod(pos, 4);
    pins_.enc_a = (q == 1 || q == 2);
    pins_.enc_b = (q == 2 || q == 3);
    pins_.enc_z = (count_ == 0);
}

void Plant::convert() {
    const double t = static_cast<double>(cycle_) * cfg_.seconds_per_clk;
    const double theta = angle_ * rad_per_count_;
    double y = cfg_.bias_v + cfg_.drift_uv_s * 1e-6 * t + amplitude_v_ * std::cos(theta - psi_rad_);
    if (sample_sigma_v_ > 0.0) y += sample_sigma_v_ * normal_(rng_);
    const double full = std::ldexp(1.0, cfg_.adc_bits - 1);
    double c = std::nearbyint(y / cfg_.adc_fs_v * full);
    c = std::clamp(c, -full, full - 1.0);
    code_ = static_cast<int32_t>(c);
    const uint32_t mask = cfg_.adc_bits >= 32 ? 0xFFFFFFFFu : ((1u << cfg_.adc_bits) - 1u);
    pins_.adc_data = static_cast<uint32_t>(code_) & mask;
}

void Plant::clock(bool step, bool dir) {
    ++cycle_;
    if (step && !last_step_) {
        ++steps_;
        double move = cfg_.counts_per_step;
        if (cfg_.step_error_counts > 0.0) move += cfg_.step_error_counts * normal_(rng_);
        commanded_ += dir ? move : -move;
    }
    last_step_ = step;

    if (angle_ != commanded_) {
        const double delta = std::clamp(commanded_ - angle_, -max_rate_, max_rate_);
        angle_ = (std::fabs(commanded_ - angle_) <= max_rate_) ? commanded_ : angle_ + delta;
        update_encoder();
    }

    phase_ = (phase_ + 1 == cfg_.adc_period_clks) ? 0 : phase_ + 1;
    if (phase_ == cfg_.adc_period_clks - 1) convert();
    pins_.adc_drdy = phase_ < cfg_.adc_period_clks / 2;
}

}  // namespace nsfpga
