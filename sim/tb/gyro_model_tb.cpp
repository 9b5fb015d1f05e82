// SPDX-License-Identifier: Apache-2.0
// gyro_model_tb: writes a sample series of one of the plant's gyro error processes
// (sim/gyro_model.h), for tests/sim/test_gyro_model.py to check its Allan deviation.
//
//   gyro_model_tb OUT N DT_S SEED PROCESS [PARAMS...]
//
// OUT receives N float64 values (native byte order), sample i at t_i = (i + 1) DT_S
// (the random processes advanced by DT_S before each sample):
//   white    ARW WINDOW_S WINDOW_SAMPLES   white noise of the plant's per-sample sigma
//   flicker  B T_MIN_S T_MAX_S RATIO       the sum of Gauss-Markov processes
//   rrw      K                             rate random walk
//   drift    D                             D t_h
//   warmup   W TAU_S                       W exp(-t / tau)
//   ring     R F_HZ TAU_S                  R exp(-t / tau) sin(2 pi f t), t from a stop at 0
//   errors   B K D W TAU_S                 the plant's slow sum (GyroErrors, its default band)
// stdout: one line "tau T_0 T_1 ..." with the flicker's time constants (flicker, errors).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "gyro_model.h"

namespace {

[[noreturn]] void usage(const char* why) {
    std::fprintf(stderr, "gyro_model_tb: %s\nusage: gyro_model_tb OUT N DT_S SEED PROCESS "
                 "[PARAMS...]\n", why);
    std::exit(2);
}

double arg(int argc, char** argv, int i) {
    if (i >= argc) usage("missing parameter");
    char* end = nullptr;
    const double v = std::strtod(argv[i], &end);
    if (end == argv[i] || *end != '\0') usage("not a number");
    return v;
}

void print_taus(const std::vector<double>& taus) {
    std::printf("tau");
    for (const double t : taus) std::printf(" %.17g", t);
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 6) usage("too few arguments");
    const char* out = argv[1];
    const long n = std::strtol(argv[2], nullptr, 10);
    const double dt = arg(argc, argv, 3);
    const uint64_t seed = std::strtoull(argv[4], nullptr, 10);
    const std::string what = argv[5];
    if (n < 1 || !(dt > 0.0)) usage("N must be >= 1 and DT_S > 0");
    std::vector<double> y(static_cast<size_t>(n));

    if (what == "white") {
        const double s = nsfpga::white_sample_sigma(arg(argc, argv, 6), arg(argc, argv, 7),
                                                    static_cast<int>(arg(argc, argv, 8)));
        nsfpga::Gauss g(nsfpga::stream_seed(seed, nsfpga::kStreamTest));
        for (auto& v : y) v = s * g();
    } else if (what == "flicker") {
        nsfpga::FlickerNoise f(arg(argc, argv, 6), arg(argc, argv, 7), arg(argc, argv, 8),
                               arg(argc, argv, 9),
                               nsfpga::stream_seed(seed, nsfpga::kStreamFlicker));
        print_taus(f.time_constants());
        for (auto& v : y) v = f.advance(dt);
    } else if (what == "rrw") {
        nsfpga::RateRandomWalk r(arg(argc, argv, 6),
                                 nsfpga::stream_seed(seed, nsfpga::kStreamRateRandomWalk));
        for (auto& v : y) v = r.advance(dt);
    } else if (what == "drift" || what == "warmup" || what == "ring") {
        const double a = arg(argc, argv, 6);
        const double b = what == "drift" ? 0.0 : arg(argc, argv, 7);
        const double c = what == "ring" ? arg(argc, argv, 8) : 0.0;
        for (long i = 0; i < n; ++i) {
            const double t = static_cast<double>(i + 1) * dt;
            y[static_cast<size_t>(i)] = what == "drift"  ? nsfpga::drift_rate(a, t)
                                        : what == "warmup" ? nsfpga::warmup_rate(a, b, t)
                                                           : nsfpga::ring_rate(a, b, c, t);
        }
    } else if (what == "errors") {
        nsfpga::GyroErrorConfig cfg;
        cfg.bias_instability = arg(argc, argv, 6);
        cfg.rrw = arg(argc, argv, 7);
        cfg.drift_per_h = arg(argc, argv, 8);
        cfg.warmup = arg(argc, argv, 9);
        cfg.warmup_tau_s = arg(argc, argv, 10);
        cfg.seed = seed;
        nsfpga::GyroErrors e(cfg);
        print_taus(e.flicker().time_constants());
        for (long i = 0; i < n; ++i) y[static_cast<size_t>(i)] = e.rate(static_cast<double>(i + 1) * dt);
    } else {
        usage("unknown process");
    }

    std::FILE* fh = std::fopen(out, "wb");
    if (!fh) usage("cannot open OUT");
    if (std::fwrite(y.data(), sizeof(double), y.size(), fh) != y.size()) usage("write failed");
    std::fclose(fh);
    return 0;
}
