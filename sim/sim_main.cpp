// SPDX-License-Identifier: Apache-2.0
// nsfpga-sim: the Verilated nsfpga_top inside a C++ plant, its UART on a pseudo-terminal.
//
// One loop iteration is one clk period. On start-up the program prints one line of JSON on
// stdout, {"pty": "/dev/pts/N", "truth": {...}}, and from then on writes to stderr only. It
// runs until SIGTERM/SIGINT, until stdin reaches EOF (the launching host holds a pipe to
// it), until its parent dies (PR_SET_PDEATHSIG) or until --max-cycles clocks.
#include <poll.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <stdexcept>
#include <string>

#include "Vnsfpga_top.h"
#include "plant.h"
#include "pty_uart.h"
#include "verilated.h"

#ifndef NSFPGA_CLKS_PER_BIT
#define NSFPGA_CLKS_PER_BIT 8  // must match the -GCLKS_PER_BIT the core is built with
#endif
#ifndef NSFPGA_DW
#define NSFPGA_DW 24
#endif
#ifndef NSFPGA_ADC_FRONTEND
#define NSFPGA_ADC_FRONTEND 0  // the core's -GADC_FRONTEND: 0 SPI ADC, 1 sigma-delta
#endif

namespace {

constexpr uint64_t kResetClks = 8;
constexpr uint64_t kServiceMask = 255;     // poll the pty every 256 clocks
constexpr int kIdlePollMs = 2;      // free-running at rest: sleep per 256 clocks
constexpr int kFrozenPollMs = 50;   // virtual time stopped: wake to check for a signal

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Options {
    nsfpga::PlantConfig plant;
    uint64_t max_cycles = 0;   // 0: no limit
    uint64_t trace_every = 0;  // 0: no trace
    bool report_cps = false;
    bool use_stdin = true;
    bool idle_wait = true;
};

const char kUsage[] =
    "usage: nsfpga-sim [options]\n"
    "The nsfpga core (Verilated) in a simulated turntable/encoder/gyro/ADC; its UART on a pty.\n"
    "Prints one JSON line {\"pty\": ..., \"truth\": {...}} on stdout, then runs until\n"
    "SIGTERM/SIGINT, EOF on stdin, the parent's death or --max-cycles.\n"
    "  --heading-deg X        heading psi, the truth (default 0)\n"
    "  --latitude-deg X       latitude, -90 < X < 90 (default 45)\n"
    "  --amplitude-v X        gyro amplitude (default 3.23 V * cos(lat) / cos(45 deg))\n"
    "  --bias-v X             gyro bias R (default 0.1)\n"
    "  --drift-uv-s X         linear drift, uV per instrument second (default 0)\n"
    "  --noise-mv X           noise sigma of one real 0.5 s window mean (default 2.1)\n"
    "  --seed N               random seed (default 1)\n"
    "  --adc spi|sd           gyro ADC: SPI ADC or sigma-delta modulator (default: the one\n"
    "                         the core is built for, ADC_FRONTEND)\n"
    "  --window-samples N     SPI ADC words in one simulated window (default 16)\n"
    "  --window-bits N        modulator bits in one simulated window, sd only (default 1024)\n"
    "  --adc-period-clks N    clocks per SPI ADC conversion, >= 2 (default 256)\n"
    "  --counts-per-step X    encoder counts per step pulse (default 16)\n"
    "  --step-error-counts X  sigma of the indexing error per step (default 0.3)\n"
    "  --clks-per-count N     the table moves at most 1 count per N clocks (default 4)\n"
    "  --start-count X        initial table angle in counts (default 0)\n"
    "  --seconds-per-clk X    instrument seconds per clock (at rest with --settle-clks;\n"
    "                         default 1e-4)\n"
    "instrument-time map (docs/scenarios.md):\n"
    "  --settle-clks N        clocks from each stop that span --settle-s; 0: no map, time\n"
    "                         runs uniformly at --seconds-per-clk (default 0)\n"
    "  --index-s X            a move, instrument seconds (default 0.2)\n"
    "  --settle-s X           instrument seconds of the --settle-clks clocks (default 2.5)\n"
    "  --stop-quiet-clks N    clocks without a step edge or motion that end a move (default 32)\n"
    "gyro error terms (0: off; rates in deg/h, times in instrument seconds):\n"
    "  --scale-v-per-deg-h X  output volts per deg/h of the terms below and the tilt\n"
    "                         (default 0.30369586440267216, the paper scenario's)\n"
    "  --bias-instability-deg-h X   flicker, Allan floor 0.664 X (default 0)\n"
    "  --flicker-tmin-s X     shortest Gauss-Markov time constant (default 0.05)\n"
    "  --flicker-tmax-s X     longest (default 1e7)\n"
    "  --rrw-deg-h-rt-h X     rate random walk, deg/h/sqrt(h) (default 0)\n"
    "  --drift-deg-h-per-h X  linear bias drift (default 0)\n"
    "  --warmup-deg-h X       warm-up X exp(-t / tau) from power-on (default 0)\n"
    "  --warmup-tau-s X       its time constant, > 0 when --warmup-deg-h is not 0\n"
    "  --ring-deg-h X         ringing X exp(-ts / tau) sin(2 pi f ts) after each stop\n"
    "  --ring-hz X            its frequency f (default 0)\n"
    "  --ring-tau-s X         its decay time tau, > 0 when --ring-deg-h is not 0\n"
    "turntable and encoder errors:\n"
    "  --index-error-arcsec X     1 sigma, where each stop comes to rest (default 0)\n"
    "  --axis-tilt-arcsec X       rotation axis from the vertical (default 0)\n"
    "  --axis-tilt-dir-deg X      toward the encoder angle X (default 0)\n"
    "  --eccentricity-arcsec X    encoder reads theta + X [sin(theta - d) + sin d] (default 0)\n"
    "  --eccentricity-dir-deg X   d (default 0)\n"
    "  --log-stops            print one line per stop to stderr:\n"
    "                         S stop cycle t_stop_s stepper_counts true_counts reading_counts\n"
    "  --adc-fs-v X           ADC full scale in volts (default 10)\n"
    "  --cpr N                encoder counts per revolution (default 460800)\n"
    "  --max-cycles N         exit after N clocks (default: no limit)\n"
    "  --report-cps           print simulated clocks per second to stderr on exit\n"
    "  --trace-every N        print the plant state to stderr every N clocks:\n"
    "                         T cycle step dir commanded angle count A B Z drdy_n code\n"
    "                           cs_n sclk miso sd_mclk sd_data sd_x\n"
    "  --no-stdin             do not watch stdin for EOF\n"
    "  --no-idle              never stop or sleep while the core is at rest (benchmarks)\n"
    "  --help                 this text\n";

[[noreturn]] void bad(const std::string& msg) {
    std::fprintf(stderr, "nsfpga-sim: %s (see --help)\n", msg.c_str());
    std::exit(2);
}

double to_double(const std::string& name, const char* s) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !std::isfinite(v))
        bad("--" + name + ": not a finite number: '" + s + "'");
    return v;
}

long long to_int(const std::string& name, const char* s, long long lo, long long hi) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s, &end, 10);
    if (end == s || *end != '\0' || errno != 0) bad("--" + name + ": not an integer: '" + s + "'");
    if (v < lo || v > hi)
        bad("--" + name + ": " + s + " outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
}

uint64_t to_u64(const std::string& name, const char* s) {
    char* end = nullptr;
    errno = 0;
    if (*s == '-' || *s == '+') bad("--" + name + ": not an unsigned integer: '" + s + "'");
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (end == s || *end != '\0' || errno != 0)
        bad("--" + name + ": not an unsigned integer: '" + s + "'");
    return v;
}

void require(bool ok, const std::string& msg) {
    if (!ok) bad(msg);
}

double nonneg(const std::string& name, const char* s) {
    const double v = to_double(name, s);
    require(v >= 0.0, "--" + name + " must be >= 0");
    return v;
}

Options parse(int argc, char** argv) {
    Options o;
    nsfpga::PlantConfig& p = o.plant;
    p.adc = NSFPGA_ADC_FRONTEND == 1 ? nsfpga::AdcKind::kSigmaDelta : nsfpga::AdcKind::kSpi;
    bool amplitude_given = false;
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg.rfind("--", 0) != 0) bad("unexpected argument '" + arg + "'");
        std::string name = arg.substr(2);
        const char* value = nullptr;
        const size_t eq = name.find('=');
        if (eq != std::string::npos) {
            value = argv[i] + 2 + eq + 1;
            name = name.substr(0, eq);
        }
        auto flag = [&]() {
            if (value) bad("--" + name + " takes no value");
        };
        auto val = [&]() -> const char* {
            if (value) return value;
            if (i + 1 >= argc) bad("--" + name + " needs a value");
            return argv[++i];
        };
        if (name == "help") {
            flag();
            std::fputs(kUsage, stdout);
            std::exit(0);
        } else if (name == "report-cps") {
            flag();
            o.report_cps = true;
        } else if (name == "no-stdin") {
            flag();
            o.use_stdin = false;
        } else if (name == "no-idle") {
            flag();
            o.idle_wait = false;
        } else if (name == "heading-deg") {
            p.heading_deg = to_double(name, val());
        } else if (name == "latitude-deg") {
            p.latitude_deg = to_double(name, val());
            require(std::fabs(p.latitude_deg) < 90.0, "--latitude-deg must be within -90..90");
        } else if (name == "amplitude-v") {
            p.amplitude_v = to_double(name, val());
            require(p.amplitude_v >= 0.0, "--amplitude-v must be >= 0");
            amplitude_given = true;
        } else if (name == "bias-v") {
            p.bias_v = to_double(name, val());
        } else if (name == "drift-uv-s") {
            p.drift_uv_s = to_double(name, val());
        } else if (name == "noise-mv") {
            p.noise_mv = to_double(name, val());
            require(p.noise_mv >= 0.0, "--noise-mv must be >= 0");
        } else if (name == "seed") {
            p.seed = to_u64(name, val());
        } else if (name == "adc") {
            const std::string v = val();
            if (v == "spi") p.adc = nsfpga::AdcKind::kSpi;
            else if (v == "sd") p.adc = nsfpga::AdcKind::kSigmaDelta;
            else bad("--adc: 'spi' or 'sd', not '" + v + "'");
        } else if (name == "window-bits") {
            p.window_bits = static_cast<int>(to_int(name, val(), 1, 1 << 30));
        } else if (name == "window-samples") {
            p.window_samples = static_cast<int>(to_int(name, val(), 1, 1 << 20));
        } else if (name == "adc-period-clks") {
            p.adc_period_clks = static_cast<int>(to_int(name, val(), 2, 1 << 30));
        } else if (name == "counts-per-step") {
            p.counts_per_step = to_double(name, val());
            require(p.counts_per_step > 0.0, "--counts-per-step must be > 0");
        } else if (name == "step-error-counts") {
            p.step_error_counts = to_double(name, val());
            require(p.step_error_counts >= 0.0, "--step-error-counts must be >= 0");
        } else if (name == "clks-per-count") {
            p.clks_per_count = static_cast<int>(to_int(name, val(), 1, 1 << 20));
        } else if (name == "start-count") {
            p.start_count = to_double(name, val());
        } else if (name == "seconds-per-clk") {
            p.seconds_per_clk = to_double(name, val());
            require(p.seconds_per_clk > 0.0, "--seconds-per-clk must be > 0");
        } else if (name == "settle-clks") {
            p.settle_clks = static_cast<int>(to_int(name, val(), 0, 1 << 30));
        } else if (name == "index-s") {
            p.index_s = nonneg(name, val());
        } else if (name == "settle-s") {
            p.settle_s = nonneg(name, val());
        } else if (name == "stop-quiet-clks") {
            p.stop_quiet_clks = static_cast<int>(to_int(name, val(), 1, 1 << 30));
        } else if (name == "scale-v-per-deg-h") {
            p.scale_v_per_deg_h = to_double(name, val());
            require(p.scale_v_per_deg_h > 0.0, "--scale-v-per-deg-h must be > 0");
        } else if (name == "bias-instability-deg-h") {
            p.bias_instability_deg_h = nonneg(name, val());
        } else if (name == "flicker-tmin-s") {
            p.flicker_t_min_s = to_double(name, val());
            require(p.flicker_t_min_s > 0.0, "--flicker-tmin-s must be > 0");
        } else if (name == "flicker-tmax-s") {
            p.flicker_t_max_s = to_double(name, val());
            require(p.flicker_t_max_s > 0.0, "--flicker-tmax-s must be > 0");
        } else if (name == "rrw-deg-h-rt-h") {
            p.rrw_deg_h_rt_h = nonneg(name, val());
        } else if (name == "drift-deg-h-per-h") {
            p.drift_deg_h_per_h = to_double(name, val());
        } else if (name == "warmup-deg-h") {
            p.warmup_deg_h = to_double(name, val());
        } else if (name == "warmup-tau-s") {
            p.warmup_tau_s = nonneg(name, val());
        } else if (name == "ring-deg-h") {
            p.ring_deg_h = nonneg(name, val());
        } else if (name == "ring-hz") {
            p.ring_hz = nonneg(name, val());
        } else if (name == "ring-tau-s") {
            p.ring_tau_s = nonneg(name, val());
        } else if (name == "index-error-arcsec") {
            p.index_error_arcsec = nonneg(name, val());
        } else if (name == "axis-tilt-arcsec") {
            p.axis_tilt_arcsec = nonneg(name, val());
        } else if (name == "axis-tilt-dir-deg") {
            p.axis_tilt_dir_deg = to_double(name, val());
        } else if (name == "eccentricity-arcsec") {
            p.eccentricity_arcsec = nonneg(name, val());
        } else if (name == "eccentricity-dir-deg") {
            p.eccentricity_dir_deg = to_double(name, val());
        } else if (name == "log-stops") {
            flag();
            p.log_stops = true;
        } else if (name == "adc-fs-v") {
            p.adc_fs_v = to_double(name, val());
            require(p.adc_fs_v > 0.0, "--adc-fs-v must be > 0");
        } else if (name == "cpr") {
            p.cpr = to_int(name, val(), 4, 1LL << 31);
        } else if (name == "max-cycles") {
            o.max_cycles = to_u64(name, val());
        } else if (name == "trace-every") {
            o.trace_every = to_u64(name, val());
            require(o.trace_every >= 1, "--trace-every must be >= 1");
        } else {
            bad("unknown option '--" + name + "'");
        }
    }
    if (!amplitude_given) p.amplitude_v = nsfpga::default_amplitude_v(p.latitude_deg);
    require(p.warmup_deg_h == 0.0 || p.warmup_tau_s > 0.0,
            "--warmup-tau-s must be > 0 when --warmup-deg-h is not 0");
    require(p.ring_deg_h == 0.0 || p.ring_tau_s > 0.0,
            "--ring-tau-s must be > 0 when --ring-deg-h is not 0");
    require(p.flicker_t_min_s < p.flicker_t_max_s,
            "--flicker-tmin-s must be below --flicker-tmax-s");
    p.adc_bits = NSFPGA_DW;
    return o;
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

// Shortest of %.15g / %.17g that reads back as the same double.
std::string num(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

const char* adc_name(nsfpga::AdcKind k) {
    return k == nsfpga::AdcKind::kSigmaDelta ? "sd" : "spi";
}

void print_startup(const std::string& pty, const Options& o) {
    const nsfpga::PlantConfig& p = o.plant;
    double heading = std::fmod(p.heading_deg, 360.0);
    if (heading < 0.0) heading += 360.0;
    std::string t;
    auto add = [&t](const char* key, const std::string& value) {
        if (!t.empty()) t += ", ";
        t += std::string("\"") + key + "\": " + value;
    };
    add("heading_deg", num(heading));
    add("amplitude_v", num(p.amplitude_v));
    add("bias_v", num(p.bias_v));
    add("latitude_deg", num(p.latitude_deg));
    add("noise_mv", num(p.noise_mv));
    add("drift_uv_s", num(p.drift_uv_s));
    add("seed", std::to_string(p.seed));
    add("adc", json_string(adc_name(p.adc)));
    add("cpr", std::to_string(p.cpr));
    add("clks_per_bit", std::to_string(NSFPGA_CLKS_PER_BIT));
    add("adc_fs_v", num(p.adc_fs_v));
    add("adc_bits", std::to_string(p.adc_bits));
    add("window_samples", std::to_string(p.window_samples));
    add("window_bits", std::to_string(p.window_bits));
    add("adc_period_clks", std::to_string(p.adc_period_clks));
    add("adc_drdy_gap_clks", std::to_string(nsfpga::drdy_gap_clks(p.adc_period_clks)));
    add("counts_per_step", num(p.counts_per_step));
    add("step_error_counts", num(p.step_error_counts));
    add("clks_per_count", std::to_string(p.clks_per_count));
    add("start_count", num(p.start_count));
    add("seconds_per_clk", num(p.seconds_per_clk));
    add("settle_clks", std::to_string(p.settle_clks));
    add("index_s", num(p.index_s));
    add("settle_s", num(p.settle_s));
    add("stop_quiet_clks", std::to_string(p.stop_quiet_clks));
    add("earth_rate_deg_h", num(nsfpga::earth_rate_deg_h()));
    add("scale_v_per_deg_h", num(p.scale_v_per_deg_h));
    add("bias_instability_deg_h", num(p.bias_instability_deg_h));
    add("flicker_tmin_s", num(p.flicker_t_min_s));
    add("flicker_tmax_s", num(p.flicker_t_max_s));
    add("rrw_deg_h_rt_h", num(p.rrw_deg_h_rt_h));
    add("drift_deg_h_per_h", num(p.drift_deg_h_per_h));
    add("warmup_deg_h", num(p.warmup_deg_h));
    add("warmup_tau_s", num(p.warmup_tau_s));
    add("ring_deg_h", num(p.ring_deg_h));
    add("ring_hz", num(p.ring_hz));
    add("ring_tau_s", num(p.ring_tau_s));
    add("index_error_arcsec", num(p.index_error_arcsec));
    add("axis_tilt_arcsec", num(p.axis_tilt_arcsec));
    add("axis_tilt_dir_deg", num(p.axis_tilt_dir_deg));
    add("eccentricity_arcsec", num(p.eccentricity_arcsec));
    add("eccentricity_dir_deg", num(p.eccentricity_dir_deg));
    std::printf("{\"pty\": %s, \"truth\": {%s}}\n", json_string(pty).c_str(), t.c_str());
    std::fflush(stdout);
}

void install_signals() {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGHUP, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
}

// Returns false when stdin reached EOF (or is unusable).
bool drain_stdin() {
    char buf[256];
    for (;;) {
        const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
        if (n > 0) return true;  // input is ignored; only its end matters
        if (n == 0) return false;
        if (errno == EINTR) continue;
        return errno == EAGAIN || errno == EWOULDBLOCK;
    }
}

}  // namespace

int main(int argc, char** argv) {
    const Options opt = parse(argc, argv);

    const pid_t parent = getppid();
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) return 0;
    install_signals();

    std::unique_ptr<nsfpga::PtyPort> port;
    try {
        port = std::make_unique<nsfpga::PtyPort>();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "nsfpga-sim: cannot open a pseudo-terminal: %s\n", e.what());
        return 1;
    }

    const bool built_sd = NSFPGA_ADC_FRONTEND == 1;
    if ((opt.plant.adc == nsfpga::AdcKind::kSigmaDelta) != built_sd)
        std::fprintf(stderr, "nsfpga-sim: warning: --adc %s, but the core is built with "
                     "ADC_FRONTEND=%d\n", adc_name(opt.plant.adc), NSFPGA_ADC_FRONTEND);
    nsfpga::Plant plant(opt.plant);
    nsfpga::UartTx host_to_core(NSFPGA_CLKS_PER_BIT);
    nsfpga::UartRx core_to_host(NSFPGA_CLKS_PER_BIT);
    std::deque<uint8_t> rx_queue;

    auto ctx = std::make_unique<VerilatedContext>();
    auto top = std::make_unique<Vnsfpga_top>(ctx.get(), "TOP");

    print_startup(port->path(), opt);
    dup2(STDERR_FILENO, STDOUT_FILENO);  // from here on nothing reaches the host's pipe

    auto apply_pins = [&](bool rst, bool rx) {
        const nsfpga::PlantPins& pins = plant.pins();
        top->rst = rst;
        top->enc_a = pins.enc_a;
        top->enc_b = pins.enc_b;
        top->enc_z = pins.enc_z;
        top->adc_drdy_n = pins.adc_drdy_n;
        top->adc_miso = pins.adc_miso;
        top->sd_data = pins.sd_data;
        top->uart_rx = rx;
    };

    top->clk = 0;
    apply_pins(true, true);
    top->eval();

    const uint64_t grace = 4096 + 64ULL * NSFPGA_CLKS_PER_BIT;
    uint64_t last_active = 0;
    bool stdin_open = opt.use_stdin;
    // Bounded runs (--max-cycles: traces, tests) and --no-idle run free; otherwise the
    // clock stops at rest (virtual time, below).
    const bool freeze = opt.idle_wait && opt.max_cycles == 0;
    const auto t0 = std::chrono::steady_clock::now();

    while (!g_stop) {
        if (opt.max_cycles && plant.cycle() >= opt.max_cycles) break;

        top->clk = 1;
        top->eval();
        ctx->timeInc(1);
        const bool busy = top->led_busy;
        const bool tx_line = top->uart_tx;
        nsfpga::CoreOutputs out;
        out.step = top->step;
        out.dir = top->dir;
        out.adc_sclk = top->adc_sclk;
        out.adc_cs_n = top->adc_cs_n;
        out.sd_mclk = top->sd_mclk;
        plant.clock(out);
        const uint64_t cyc = plant.cycle();
        const bool in_reset = cyc <= kResetClks;

        uint8_t byte = 0;
        if (!in_reset && core_to_host.tick(tx_line, byte)) port->send(&byte, 1);
        const bool rx_line = in_reset ? true : host_to_core.tick(rx_queue);

        apply_pins(cyc < kResetClks, rx_line);
        top->clk = 0;
        top->eval();
        ctx->timeInc(1);

        if (opt.trace_every && cyc % opt.trace_every == 0) {
            const nsfpga::PlantPins& p = plant.pins();
            std::fprintf(stderr,
                         "T %llu %d %d %.6f %.6f %lld %d %d %d %d %d %d %d %d %d %d %.12g\n",
                         static_cast<unsigned long long>(cyc), int(out.step), int(out.dir),
                         plant.commanded_counts(), plant.angle_counts(),
                         static_cast<long long>(plant.count()), int(p.enc_a), int(p.enc_b),
                         int(p.enc_z), int(p.adc_drdy_n), plant.adc_code(), int(out.adc_cs_n),
                         int(out.adc_sclk), int(p.adc_miso), int(out.sd_mclk), int(p.sd_data),
                         plant.sd_input());
        }

        if ((cyc & kServiceMask) != 0) continue;

        port->flush();
        const bool working = busy || plant.angle_counts() != plant.commanded_counts();
        const bool talking = host_to_core.busy() || !rx_queue.empty() || core_to_host.busy();
        if (working || talking) last_active = cyc;
        const bool rested = cyc - last_active > grace;
        // Virtual time: at rest (no seek, no network work, the table still, the UART quiet
        // for `grace` clocks) the instrument's clock stops until the host sends again, and
        // while at rest a request is taken only then. So the clock at which a request enters
        // never depends on how fast the host or this machine is, and the same commands give
        // the same seek, record for record. While the core works the host is heard at once.
        const bool frozen = freeze && rested;
        const bool listen = !freeze || working || frozen;
        const bool nap = !freeze && opt.idle_wait && rested;
        for (;;) {
            pollfd fds[2] = {{port->master_fd(), POLLIN, 0}, {STDIN_FILENO, POLLIN, 0}};
            if ((frozen || nap) && port->output_pending()) fds[0].events |= POLLOUT;
            const int nfds = stdin_open ? 2 : 1;
            const int r = poll(fds, nfds, frozen ? kFrozenPollMs : nap ? kIdlePollMs : 0);
            if (r < 0) break;  // EINTR: g_stop is checked at the top
            bool heard = false;
            if (listen && (fds[0].revents & POLLIN)) {
                if (port->read_into(rx_queue) > 0) {
                    last_active = cyc;
                    heard = true;
                }
            }
            if (fds[0].revents & POLLOUT) port->flush();
            if (stdin_open && fds[1].revents) {
                if ((fds[1].revents & POLLNVAL) || !(fds[1].revents & POLLIN) || !drain_stdin()) {
                    stdin_open = false;
                    g_stop = 1;  // EOF or hangup on stdin: the host is gone
                }
            }
            if (!frozen || heard || g_stop) break;
        }
    }

    top->final();
    const nsfpga::AdcStats& st = plant.stats();
    if (opt.plant.adc == nsfpga::AdcKind::kSpi)
        std::fprintf(stderr, "nsfpga-sim: adc spi: %llu conversions, %llu reads, %llu overruns, "
                     "%llu clipped\n", static_cast<unsigned long long>(st.conversions),
                     static_cast<unsigned long long>(st.reads),
                     static_cast<unsigned long long>(st.overruns),
                     static_cast<unsigned long long>(st.clipped));
    else
        std::fprintf(stderr, "nsfpga-sim: adc sd: %llu modulator clocks, %llu ones, "
                     "%llu clipped\n", static_cast<unsigned long long>(st.modulator_clocks),
                     static_cast<unsigned long long>(st.ones),
                     static_cast<unsigned long long>(st.clipped));
    if (core_to_host.framing_errors())
        std::fprintf(stderr, "nsfpga-sim: %llu framing errors on uart_tx\n",
                     static_cast<unsigned long long>(core_to_host.framing_errors()));
    if (opt.report_cps) {
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "nsfpga-sim: %llu clocks in %.3f s: %.0f clocks/s\n",
                     static_cast<unsigned long long>(plant.cycle()), s,
                     s > 0 ? static_cast<double>(plant.cycle()) / s : 0.0);
    }
    return 0;
}
