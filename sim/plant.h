// The instrument around the FPGA: turntable, encoder, gyro and parallel ADC.
//
// One call of Plant::clock() is one period of the core's clk. The plant reads the core's
// step/dir outputs sampled at that rising edge and produces the encoder and ADC inputs the
// core sees at the next one.
//
// Turntable: each rising edge of step moves the commanded position by counts_per_step
// encoder counts (forward if dir = 1) plus a normal indexing error (sigma
// step_error_counts). The true angle (double, in counts) follows the commanded position at
// no more than 1 count per clks_per_count clocks, so encoder edges are never closer than
// that.
// Encoder: count = floor(angle) mod CPR; {A,B} from the position mod 4 with the forward
// sequence 00, 10, 11, 01; Z high while count == 0.
// Gyro: y = R + drift * t + A cos(theta - psi) + noise, theta the true angle in radians,
// t = cycles * seconds_per_clk; each ADC sample gets white noise of sigma
// noise_mv * sqrt(window_samples) so that a window mean has the real 0.5 s window's noise.
// ADC: a conversion every adc_period_clks clocks; data = round(y / FS * 2^(DW-1)) clamped
// to sDW, changed one clock before drdy rises; drdy high for the first half of the period.
#pragma once

#include <cstdint>
#include <random>

namespace nsfpga {

struct PlantConfig {
    double heading_deg = 0.0;        // psi, the truth, in the encoder frame
    double latitude_deg = 45.0;
    double amplitude_v = -1.0;       // < 0: 3.23 V * cos(latitude) / cos(45 deg)
    double bias_v = 0.1;             // R
    double drift_uv_s = 0.0;
    double noise_mv = 2.1;           // sigma of one real 0.5 s window mean
    uint64_t seed = 1;
    int window_samples = 16;         // ADC samples in one simulated window
    int adc_period_clks = 64;
    double counts_per_step = 16.0;
    double step_error_counts = 0.3;
    int clks_per_count = 4;
    double start_count = 0.0;
    double seconds_per_clk = 1.0e-4; // time compression, given by the host
    double adc_fs_v = 10.0;
    int64_t cpr = 460800;
    int adc_bits = 24;               // DW of the core
};

// Default gyro amplitude: the paper scenario's 3.23 V at 45 deg, scaled by cos(latitude).
double default_amplitude_v(double latitude_deg);

struct PlantPins {
    bool enc_a = false;
    bool enc_b = false;
    bool enc_z = false;
    bool adc_drdy = false;
    uint32_t adc_data = 0;           // DW-bit two's complement, upper bits zero
};

class Plant {
public:
    explicit Plant(const PlantConfig& cfg);

    // Advance one clock; step and dir are the core's outputs at this rising edge.
    void clock(bool step, bool dir);

    const PlantPins& pins() const { return pins_; }
    uint64_t cycle() const { return cycle_; }
    double angle_counts() const { return angle_; }
    double commanded_counts() const { return commanded_; }
    int64_t count() const { return count_; }
    int32_t adc_code() const { return code_; }
    double amplitude_v() const { return amplitude_v_; }
    uint64_t steps() const { return steps_; }

private:
    void update_encoder();
    void convert();

    PlantConfig cfg_;
    double amplitude_v_;
    double psi_rad_;
    double rad_per_count_;
    double sample_sigma_v_;
    double max_rate_;                // counts per clock
    std::mt19937_64 rng_;
    std::normal_distribution<double> normal_{0.0, 1.0};

    uint64_t cycle_ = 0;
    uint64_t steps_ = 0;
    bool last_step_ = false;
    double commanded_;
    double angle_;
    int64_t count_ = 0;
    int phase_;                      // ADC period phase, 0 = drdy rises
    int32_t code_ = 0;
    PlantPins pins_;
};

}  // namespace nsfpga
