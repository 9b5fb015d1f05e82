// SPDX-License-Identifier: Apache-2.0
// The instrument around the FPGA: see plant.h.
#include "plant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nsfpga {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kPaperAmplitudeV = 3.23;  // the paper scenario's amplitude at 45 deg
constexpr double kPaperLatitudeDeg = 45.0;
constexpr int kDrdyGapClks = 4;            // drdy_n high before a conversion, if not read
constexpr double kArcsecPerTurn = 1296000.0;

GyroErrorConfig error_config(const PlantConfig& cfg) {
    GyroErrorConfig e;
    e.bias_instability = cfg.bias_instability_deg_h;
    e.flicker_t_min_s = cfg.flicker_t_min_s;
    e.flicker_t_max_s = cfg.flicker_t_max_s;
    e.rrw = cfg.rrw_deg_h_rt_h;
    e.drift_per_h = cfg.drift_deg_h_per_h;
    e.warmup = cfg.warmup_deg_h;
    e.warmup_tau_s = cfg.warmup_tau_s;
    e.seed = cfg.seed;
    return e;
}

int64_t floor_mod(int64_t a, int64_t m) {
    const int64_t r = a % m;
    return r < 0 ? r + m : r;
}
}  // namespace

int drdy_gap_clks(int adc_period_clks) {
    return std::clamp(adc_period_clks / 2, 1, kDrdyGapClks);
}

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
      bit_sigma_(cfg.noise_mv * 1e-3 * std::sqrt(static_cast<double>(cfg.window_bits))
                 / cfg.adc_fs_v),
      full_(std::ldexp(1.0, cfg.adc_bits - 1)),
      mask_(cfg.adc_bits >= 32 ? 0xFFFFFFFFu : ((1u << cfg.adc_bits) - 1u)),
      max_rate_(1.0 / static_cast<double>(cfg.clks_per_count)),
      drdy_gap_(drdy_gap_clks(cfg.adc_period_clks)),
      rng_(cfg.seed),
      extra_on_(cfg.bias_instability_deg_h != 0.0 || cfg.rrw_deg_h_rt_h != 0.0 ||
                cfg.drift_deg_h_per_h != 0.0 || cfg.warmup_deg_h != 0.0 ||
                cfg.ring_deg_h != 0.0 || cfg.axis_tilt_arcsec != 0.0),
      errors_(error_config(cfg)),
      index_gauss_(stream_seed(cfg.seed, kStreamIndexError)),
      index_sigma_counts_(cfg.index_error_arcsec * static_cast<double>(cfg.cpr) / kArcsecPerTurn),
      tilt_v_(cfg.scale_v_per_deg_h * earth_rate_deg_h() * std::sin(cfg.latitude_deg * kPi / 180.0)
              * (cfg.axis_tilt_arcsec / kArcsecPerTurn * 2.0 * kPi)),
      tilt_dir_rad_(cfg.axis_tilt_dir_deg * kPi / 180.0),
      ecc_counts_(cfg.eccentricity_arcsec * static_cast<double>(cfg.cpr) / kArcsecPerTurn),
      ecc_dir_rad_(cfg.eccentricity_dir_deg * kPi / 180.0),
      commanded_(cfg.start_count),
      angle_(cfg.start_count) {
    update_encoder();
}

double Plant::reading_at(double angle_counts) const {
    if (ecc_counts_ == 0.0) return angle_counts;
    const double theta = angle_counts * rad_per_count_;
    return angle_counts + ecc_counts_ * (std::sin(theta - ecc_dir_rad_) + std::sin(ecc_dir_rad_));
}

double Plant::encoder_reading_counts() const { return reading_at(angle_); }

void Plant::update_encoder() {
    const int64_t pos = static_cast<int64_t>(std::floor(reading_at(angle_)));
    count_ = floor_mod(pos, cfg_.cpr);
    // Quadrature phase from the unwrapped position: identical to count mod 4 when CPR is a
    // multiple of 4 (a 4x-decoded encoder), and never an illegal jump at the wrap otherwise.
    const int64_t q = floor_mod(pos, 4);
    pins_.enc_a = (q == 1 || q == 2);
    pins_.enc_b = (q == 2 || q == 3);
    pins_.enc_z = (count_ == 0);
}

double Plant::gyro_v() {
    const double theta = angle_ * rad_per_count_;
    const double y =
        cfg_.bias_v + cfg_.drift_uv_s * 1e-6 * t_ + amplitude_v_ * std::cos(theta - psi_rad_);
    if (!extra_on_) return y;  // the legacy y, bit for bit
    double rate = errors_.rate(t_);
    if (stops_ > 0) rate += ring_rate(cfg_.ring_deg_h, cfg_.ring_hz, cfg_.ring_tau_s, t_ - t_stop_);
    return y + (cfg_.scale_v_per_deg_h * rate - tilt_v_ * std::cos(theta - tilt_dir_rad_));
}

void Plant::end_move() {
    ++stops_;
    stepper_counts_ = commanded_;
    const bool mapped = cfg_.settle_clks > 0;
    t_stop_ = mapped ? t_move_start_ + cfg_.index_s
                     : static_cast<double>(cycle_ - static_cast<uint64_t>(quiet_)) *
                           cfg_.seconds_per_clk;
    settle_k_ = static_cast<uint64_t>(quiet_);
    motion_ = mapped ? Phase::kSettle : Phase::kRest;
    if (index_sigma_counts_ > 0.0) commanded_ += index_sigma_counts_ * index_gauss_();
    if (cfg_.log_stops)
        std::fprintf(stderr, "S %llu %llu %.17g %.17g %.17g %.17g\n",
                     static_cast<unsigned long long>(stops_),
                     static_cast<unsigned long long>(cycle_), t_stop_, stepper_counts_,
                     commanded_, reading_at(commanded_));
}

void Plant::advance_time(bool stepped, bool moved) {
    bool stopped = false;
    if (stepped && motion_ != Phase::kMove) {  // a move begins
        motion_ = Phase::kMove;
        t_move_start_ = t_;
        quiet_ = 0;
    }
    if (motion_ == Phase::kMove) {
        if (stepped || moved) {
            quiet_ = 0;
        } else if (++quiet_ >= cfg_.stop_quiet_clks) {
            end_move();
            stopped = true;
        }
    }
    if (cfg_.settle_clks <= 0) {  // no map: uniform time
        t_ = static_cast<double>(cycle_) * cfg_.seconds_per_clk;
        return;
    }
    switch (motion_) {
    case Phase::kMove:
        t_ = t_move_start_;
        break;
    case Phase::kSettle:
        if (!stopped) ++settle_k_;
        if (settle_k_ < static_cast<uint64_t>(cfg_.settle_clks)) {
            t_ = t_stop_ + static_cast<double>(settle_k_) * (cfg_.settle_s / cfg_.settle_clks);
            break;
        }
        motion_ = Phase::kRest;
        t_rest0_ = t_stop_ + cfg_.settle_s;
        rest_k_ = 0;
        t_ = t_rest0_;
        break;
    case Phase::kRest:
        ++rest_k_;
        t_ = t_rest0_ + static_cast<double>(rest_k_) * cfg_.seconds_per_clk;
        break;
    }
}

void Plant::convert() {
    double y = gyro_v();
    if (sample_sigma_v_ > 0.0) y += sample_sigma_v_ * normal_(rng_);
    const double c = std::nearbyint(y / cfg_.adc_fs_v * full_);
    const double clamped = std::clamp(c, -full_, full_ - 1.0);
    if (clamped != c) ++stats_.clipped;
    code_ = static_cast<int32_t>(clamped);
}

void Plant::spi_clock(const CoreOutputs& in) {
    // The slave: cs_n falling loads the word, each rising sclk puts the next bit out.
    const bool cs_fall = !in.adc_cs_n && last_cs_n_;
    const bool sclk_rise = in.adc_sclk && !last_sclk_;
    last_cs_n_ = in.adc_cs_n;
    last_sclk_ = in.adc_sclk;
    if (in.adc_cs_n) {
        pins_.adc_miso = false;
    } else {
        if (cs_fall) {
            shift_ = static_cast<uint32_t>(code_) & mask_;
            shift_id_ = word_id_;
            sclk_rises_ = 0;
            pins_.adc_miso = (shift_ >> (cfg_.adc_bits - 1)) & 1u;
        }
        if (sclk_rise) {
            ++sclk_rises_;
            if (sclk_rises_ == 1) {
                ++stats_.reads;
                if (shift_id_ == word_id_ && word_id_ != 0) {
                    word_read_ = true;
                    pins_.adc_drdy_n = true;
                }
            }
            const int bit = cfg_.adc_bits - sclk_rises_;
            pins_.adc_miso = bit >= 0 && ((shift_ >> bit) & 1u);
        }
    }

    // The converter: a word every adc_period_clks clocks.
    phase_ = (phase_ + 1 == cfg_.adc_period_clks) ? 0 : phase_ + 1;
    if (phase_ == cfg_.adc_period_clks - drdy_gap_) pins_.adc_drdy_n = true;
    if (phase_ == 0) {
        if (word_id_ != 0 && !word_read_) ++stats_.overruns;
        convert();
        ++word_id_;
        ++stats_.conversions;
        word_read_ = false;
        pins_.adc_drdy_n = false;
    }
}

void Plant::sd_clock(const CoreOutputs& in) {
    const bool rise = in.sd_mclk && !last_mclk_;
    last_mclk_ = in.sd_mclk;
    if (!rise) return;
    double x = gyro_v() / cfg_.adc_fs_v;
    if (bit_sigma_ > 0.0) x += bit_sigma_ * normal_(rng_);
    const double clamped = std::clamp(x, -1.0, 1.0);
    if (clamped != x) ++stats_.clipped;
    sd_x_ = clamped;
    code_ = static_cast<int32_t>(std::clamp(std::nearbyint(sd_x_ * full_), -full_, full_ - 1.0));
    const double v = s2_ >= 0.0 ? 1.0 : -1.0;
    pins_.sd_data = v > 0.0;
    const double s1 = s1_;
    s1_ += sd_x_ - v;
    s2_ += s1 - 2.0 * v;
    ++stats_.modulator_clocks;
    if (pins_.sd_data) ++stats_.ones;
}

void Plant::clock(const CoreOutputs& in) {
    ++cycle_;
    const bool stepped = in.step && !last_step_;
    if (stepped) {
        ++steps_;
        double move = cfg_.counts_per_step;
        if (cfg_.step_error_counts > 0.0) move += cfg_.step_error_counts * normal_(rng_);
        commanded_ += in.dir ? move : -move;
    }
    last_step_ = in.step;

    const bool moved = angle_ != commanded_;
    if (moved) {
        const double delta = std::clamp(commanded_ - angle_, -max_rate_, max_rate_);
        angle_ = (std::fabs(commanded_ - angle_) <= max_rate_) ? commanded_ : angle_ + delta;
        update_encoder();
    }
    advance_time(stepped, moved);

    if (cfg_.adc == AdcKind::kSpi) spi_clock(in);
    else sd_clock(in);
}

}  // namespace nsfpga
