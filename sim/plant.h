// SPDX-License-Identifier: Apache-2.0
// The instrument around the FPGA: turntable, encoder, gyro and its ADC (an SPI ADC or a
// sigma-delta modulator). docs/scenarios.md states the models, frames and signs.
//
// One call of Plant::clock() is one period of the core's clk. The plant reads the core's
// outputs sampled at that rising edge (step/dir, the SPI ADC's sclk/cs_n, the modulator
// clock) and produces the encoder and ADC inputs the core sees at the next one.
//
// Frames: theta is the table's true angle, counter-clockwise (forward, dir = 1) from the
// encoder's zero (the index); angle() holds it in counts. The gyro's sensitive axis is
// horizontal; at theta = 0 it points heading_deg east of true north, so the north
// component of the Earth rate it senses is Omega cos(lat) cos(theta - psi), psi =
// heading_deg.
//
// Turntable: each rising edge of step moves the commanded position by counts_per_step
// encoder counts (forward if dir = 1) plus a normal error (sigma step_error_counts, the
// stepper's own, from the legacy random stream). The true angle (double, in counts)
// follows the commanded position at no more than 1 count per clks_per_count clocks, so
// encoder edges are never closer than that. A move begins at a step edge while the table
// is not moving and ends (the stop) when neither a step edge nor motion came for
// stop_quiet_clks clocks; at the stop the table comes to rest an indexing error
// N(0, index_error_arcsec) away from where the stepper put it (it creeps there at the same
// rate; its own stream), and the stop's time is the last clock of motion.
// Encoder: reading r = theta + e(theta), e = eccentricity [sin(theta - delta) + sin(delta)]
// (an eccentric disc's first harmonic, zero at the index); count = floor(r) mod CPR;
// {A,B} from floor(r) mod 4 with the forward sequence 00, 10, 11, 01; Z high while
// count == 0. The gyro sees the true theta.
// Gyro: y = R + drift_uv_s t + A cos(theta - psi) [+ scale (e_slow(t) + ring(t - t_stop))
//   - tilt_v cos(theta - alpha)] (+ white noise at the ADC), A = amplitude_v, tilt_v =
//   scale Omega sin(lat) beta (the axis tilted by beta toward alpha: the sensitive axis'
//   elevation is -beta cos(theta - alpha)), e_slow the flicker, rate random walk, drift and
//   warm-up of gyro_model.h in deg/h. The bracket is skipped when every term in it is off,
//   so a plant without them computes exactly the legacy y.
// Instrument time t (seconds): with settle_clks = 0 it is cycles x seconds_per_clk. With
//   settle_clks > 0 (the host's map): t runs at seconds_per_clk (window_s per window's
//   clocks) while the table rests; it stands still during a move, which counts as index_s
//   in all (t_stop = t at the move's start + index_s); the settle_clks clocks after the
//   stop span settle_s (t = t_stop + k settle_s / settle_clks); then seconds_per_clk again.
//
// SPI ADC (adc = kSpi; 24 bits, two's complement, MSB first, SPI mode 1: CPOL = 0,
// CPHA = 1): a conversion completes every adc_period_clks clocks, at cycles k *
// adc_period_clks (k >= 1): the word round(y / FS * 2^(DW-1)), y with white noise of sigma
// noise_mv * sqrt(window_samples) (so a window mean has the real 0.5 s window's noise),
// clamped to [-2^(DW-1), 2^(DW-1) - 1], is latched and drdy_n goes low. drdy_n goes high
// at the first rising edge of sclk of a read (cs_n low) of that word, or, if it was not
// read, drdy_gap_clks(adc_period_clks) = min(4, max(1, adc_period_clks / 2)) clocks before
// the next conversion completes; a word that no read started on by the next conversion is
// an overrun. cs_n falling loads the latched word into the output shift register and puts
// its MSB on miso; the i-th rising edge of sclk (i = 1..DW) while cs_n is low puts bit
// DW - i on miso (so the MSB stays for the first sclk period), later edges put 0, and the
// FPGA samples bit DW - i on the i-th falling edge. miso is 0 while cs_n is high. A read
// whose cs_n fell before a conversion goes on with the older word (and does not count as a
// read of the new one).
//
// Sigma-delta modulator (adc = kSigmaDelta): a 2nd-order single-bit modulator with
// distributed feedback (CIFB, two delaying integrators, feedback gains 1 and 2), clocked by
// the rising edges of sd_mclk: at each one, v = (s2 >= 0 ? +1 : -1) goes out on sd_data
// (1 = +1), then s1 += x - v and s2 += s1_old - 2 v, so V = z^-2 X + (1 - z^-1)^2 E.
// x = y / FS + n, clamped to [-1, 1], n white with sigma noise_mv * sqrt(window_bits) / FS
// (so a window of window_bits bits has the real window's noise). The integrators are ideal
// (stable for |x| <= 1 here, |s1| < 4).
#pragma once

#include <cstdint>
#include <random>

#include "gyro_model.h"

namespace nsfpga {

enum class AdcKind { kSpi, kSigmaDelta };

struct PlantConfig {
    double heading_deg = 0.0;        // psi, the truth, in the encoder frame
    double latitude_deg = 45.0;
    double amplitude_v = -1.0;       // < 0: 3.23 V * cos(latitude) / cos(45 deg)
    double bias_v = 0.1;             // R
    double drift_uv_s = 0.0;         // legacy linear drift, uV per instrument second
    double noise_mv = 2.1;           // sigma of one real 0.5 s window mean
    uint64_t seed = 1;
    AdcKind adc = AdcKind::kSpi;
    int window_samples = 16;         // SPI ADC words in one simulated window
    int window_bits = 1024;          // modulator bits in one simulated window (sigma-delta)
    int adc_period_clks = 256;       // SPI ADC: clocks per conversion
    double counts_per_step = 16.0;
    double step_error_counts = 0.3;
    int clks_per_count = 4;
    double start_count = 0.0;
    double seconds_per_clk = 1.0e-4; // instrument seconds per clock at rest, given by the host
    // instrument-time map (settle_clks = 0: none, t = cycles x seconds_per_clk)
    int settle_clks = 0;             // clocks from a stop that span settle_s
    double index_s = 0.2;            // a move, in instrument seconds
    double settle_s = 2.5;
    int stop_quiet_clks = 32;        // clocks without a step edge or motion that end a move
    // gyro error terms (deg/h unless said; 0: off), gyro_model.h
    double scale_v_per_deg_h = 0.30369586440267216;  // the paper scenario's
    double bias_instability_deg_h = 0.0;
    double flicker_t_min_s = 0.05;
    double flicker_t_max_s = 1.0e7;
    double rrw_deg_h_rt_h = 0.0;
    double drift_deg_h_per_h = 0.0;
    double warmup_deg_h = 0.0;
    double warmup_tau_s = 0.0;
    double ring_deg_h = 0.0;
    double ring_hz = 0.0;
    double ring_tau_s = 0.0;
    // turntable and encoder errors
    double index_error_arcsec = 0.0;    // 1 sigma, each stop
    double axis_tilt_arcsec = 0.0;
    double axis_tilt_dir_deg = 0.0;     // alpha, in the encoder frame
    double eccentricity_arcsec = 0.0;
    double eccentricity_dir_deg = 0.0;  // delta, in the encoder frame
    bool log_stops = false;             // one stderr line per stop (Plant::clock)
    double adc_fs_v = 10.0;
    int64_t cpr = 460800;
    int adc_bits = 24;               // DW of the core
};

// Clocks that drdy_n goes high before a conversion completes when its word was not read.
int drdy_gap_clks(int adc_period_clks);

// Default gyro amplitude: the paper scenario's 3.23 V at 45 deg, scaled by cos(latitude).
double default_amplitude_v(double latitude_deg);

// What the core drives into the plant (its outputs just after a rising edge of clk).
struct CoreOutputs {
    bool step = false;
    bool dir = false;
    bool adc_sclk = false;
    bool adc_cs_n = true;
    bool sd_mclk = false;
};

// What the plant drives into the core.
struct PlantPins {
    bool enc_a = false;
    bool enc_b = false;
    bool enc_z = false;
    bool adc_drdy_n = true;
    bool adc_miso = false;
    bool sd_data = false;
};

struct AdcStats {
    uint64_t conversions = 0;        // SPI: words latched
    uint64_t reads = 0;              // SPI: reads started (cs_n low and a rising sclk)
    uint64_t overruns = 0;           // SPI: words no read started on before the next one
    uint64_t clipped = 0;            // SPI: words clamped to a clip code; SD: inputs clamped
    uint64_t modulator_clocks = 0;   // SD: rising edges of sd_mclk
    uint64_t ones = 0;               // SD: bits that were 1
};

class Plant {
public:
    explicit Plant(const PlantConfig& cfg);

    // Advance one clock; `in` are the core's outputs at this rising edge.
    void clock(const CoreOutputs& in);

    const PlantPins& pins() const { return pins_; }
    const AdcStats& stats() const { return stats_; }
    uint64_t cycle() const { return cycle_; }
    double angle_counts() const { return angle_; }
    double commanded_counts() const { return commanded_; }
    int64_t count() const { return count_; }
    int32_t adc_code() const { return code_; }   // SPI: the latched word; SD: x in codes
    double sd_input() const { return sd_x_; }    // SD: the last modulator input x
    double amplitude_v() const { return amplitude_v_; }
    uint64_t steps() const { return steps_; }
    double time_s() const { return t_; }          // instrument time of this clock
    uint64_t stops() const { return stops_; }
    double encoder_reading_counts() const;        // r = theta + e(theta), in counts

private:
    enum class Phase { kRest, kMove, kSettle };

    double reading_at(double angle_counts) const;
    void update_encoder();
    void advance_time(bool stepped, bool moved);
    void end_move();
    double gyro_v();
    void convert();
    void spi_clock(const CoreOutputs& in);
    void sd_clock(const CoreOutputs& in);

    PlantConfig cfg_;
    double amplitude_v_;
    double psi_rad_;
    double rad_per_count_;
    double sample_sigma_v_;          // SPI: noise per word
    double bit_sigma_;               // SD: noise per modulator input, in parts of FS
    double full_;                    // 2^(DW-1)
    uint32_t mask_;                  // DW ones
    double max_rate_;                // counts per clock
    int drdy_gap_;
    std::mt19937_64 rng_;            // the legacy stream: white noise, stepper error
    std::normal_distribution<double> normal_{0.0, 1.0};

    // gyro and turntable error terms
    bool extra_on_;                  // any term of the bracket in y (plant.h header)
    GyroErrors errors_;
    Gauss index_gauss_;
    double index_sigma_counts_;
    double tilt_v_;
    double tilt_dir_rad_;
    double ecc_counts_;
    double ecc_dir_rad_;

    // instrument time
    Phase motion_ = Phase::kRest;    // rest, move or settle (the time map)
    double t_ = 0.0;
    double t_rest0_ = 0.0;           // t where the current rest began
    uint64_t rest_k_ = 0;            // clocks since then
    double t_move_start_ = 0.0;
    double t_stop_ = 0.0;            // t of the last stop
    uint64_t settle_k_ = 0;          // clocks since the last stop
    int quiet_ = 0;                  // clocks without a step edge or motion in a move
    uint64_t stops_ = 0;
    double stepper_counts_ = 0.0;    // where the stepper put the table at the last stop

    uint64_t cycle_ = 0;
    uint64_t steps_ = 0;
    bool last_step_ = false;
    double commanded_;
    double angle_;
    int64_t count_ = 0;

    // SPI ADC
    int phase_ = 0;                  // clocks since the last conversion completed
    int32_t code_ = 0;               // the latched word
    uint64_t word_id_ = 0;           // conversions so far; 0: nothing latched yet
    bool word_read_ = false;         // a read started on the latched word
    uint32_t shift_ = 0;             // the word being read out
    uint64_t shift_id_ = 0;          // the conversion it came from
    int sclk_rises_ = 0;             // rising sclk edges since cs_n fell
    bool last_sclk_ = false;
    bool last_cs_n_ = true;

    // Sigma-delta modulator
    bool last_mclk_ = false;
    double s1_ = 0.0;
    double s2_ = 0.0;
    double sd_x_ = 0.0;

    AdcStats stats_;
    PlantPins pins_;
};

}  // namespace nsfpga
