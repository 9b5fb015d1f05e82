// SPDX-License-Identifier: Apache-2.0
// sequencer: indexes the turntable through cfg_npos positions and acquires one window at
// each (a seek); or, holding the turntable, acquires cfg_static_windows windows back to back
// (a static recording).
//
// start (pulse, while idle): c0 = enc_count; the target accumulator T (a count with 32
// fractional bits) = c0 . 2^31 (the +1/2 rounds); target 0 = c0. npos and the step are
// latched here; the timing registers are read live. Per position i:
//   MOVE    check arrival; if not arrived give a step pulse (step high cfg_step_half
//           clocks, then low cfg_step_half clocks; 0 is taken as 1) and check again.
//           Arrived: d = (target - enc_count) mod CPR is 0 or >= CPR/2 (reached or
//           passed). The check is made before every step pulse, so there is no step when
//           already there.
//   STABLE  wait until the encoder has not changed (enc_moved low) for cfg_stable
//           consecutive clocks (the quiet time already spent in the last step counts).
//           Reaching this is "in position".
//   SETTLE  wait cfg_settle clocks, then pulse integ_start and latch pos_count.
//   ACQ     wait until integ_busy falls (the record was accepted downstream), then
//           T += step_int . step_frac (mod CPR . 2^32), next target = T >> 32.
// Timeout: cfg_timeout != 0 and the position not in place within cfg_timeout clocks of
// the first clock of its move (the clocks of MOVE and STABLE) -> timeout_err, done, stop.
// abort (pulse, while busy): stop at once (done, aborted); the integrator may finish.
// After the last record was accepted: acc_finish pulse, done. npos = 0 ends at once
// (done, no acc_finish).
// Static recording: record (pulse, while idle; start wins when both come together):
//   no step, no move, no settling, no acc_clear: integ_start at once with integ_nwin =
//   cfg_static_windows (u(WINW+1), 1 .. 2^WINW; a seek's windows get integ_nwin = 1), so the
//   integrator runs that many windows of cfg_window samples back to back; `recording` is high
//   throughout (the top marks the records static and keeps them from the seek accumulator).
//   Each integ_win_end (the integrator's pulse with a window's last sample, the clock its tag
//   is sampled) advances pos_index (the window number mod 2^16) and starts the next window's
//   flags. When integ_busy falls (the last record accepted or dropped): done, no acc_finish.
//   cfg_static_windows = 0 ends at once (done). abort: stop at once (done, aborted) and
//   integ_stop (= abort while recording, combinational) ends the integrator's acquisition:
//   the window in progress gives no record; records of finished windows still go out.
// Exact timing, in rising edges: start at edge s -> acc_clear after s, first arrival
// check at edge s+1 (with the enc_count of that edge); a step decided at edge e is high
// after edges e .. e+h-1, the next check is at edge e+2h (h = cfg_step_half). Arrival at
// edge A -> stability checked at edges A+1, A+2, ...: in position at the first such edge
// P where enc_moved was low at the last cfg_stable edges up to P. integ_start is high
// after edge P+1+cfg_settle (pos_count = enc_count at that edge). integ_busy is not
// looked at in the clock after integ_start; the first edge E after that with
// integ_busy low starts the next position (first check at E+1) or finishes (acc_finish
// after E). Timeout at edge M+cfg_timeout-1, M the position's first check edge.
// pos_flags: bit0 MOVED = enc_moved at an edge of ACQ (from the edge after integ_start);
// bit1 ILLEGAL = enc_illegal at an edge from the position's start edge (s or E) on;
// bits 3:2 = pos_events[1:0] (index-check error, ADC overrun in the core), the same way.
// pos_index, pos_count stay fixed and pos_flags only gains bits while integ_busy.
// A static window's flags: the same events, at the edges from the one with the previous
// window's integ_win_end (for window 0: the record edge r, MOVED from r + 1) up to the edge
// before its own integ_win_end, so every edge's events go to exactly one window. Exact timing:
// record at edge r -> integ_start high after r; integ_busy not looked at at edge r + 1; the
// first edge E >= r + 2 with integ_busy low: done after E.
// Latency: per position, as above; integ_nsamp is cfg_window and integ_nwin cfg_static_windows
// or 1 (combinational).
// Formats: counts (enc_count, targets, pos_count, cfg_step_int) u(CW) in 0 .. CPR-1;
// cfg_step_frac u32 in 2^-32 counts; T u(CW) integer . u32 fraction; cfg_npos u(PW+1),
// 0 .. 2^PW; cfg_settle, cfg_step_half, cfg_stable, cfg_timeout unsigned clocks; cfg_window
// u(NW) samples; cfg_static_windows, integ_nwin u(WINW+1) windows; pos_index u16; pos_flags
// bits 3:0 as above, 15:4 zero.
`default_nettype none

module sequencer #(
    parameter CPR = 460800,          // encoder counts per revolution, >= 2
    parameter CW  = $clog2(CPR),     // count width, bits (derived: leave at the default)
    parameter NW  = 20,              // window length width (cfg_window, integ_nsamp), bits
    parameter PW  = 12,              // positions per seek up to 2^PW (cfg_npos is PW + 1 bits)
    parameter WINW = 20              // static windows up to 2^WINW (cfg_static_windows: WINW + 1 bits)
) (
    input  wire          clk,
    input  wire          rst,
    input  wire          start,
    input  wire          record,
    /* verilator lint_off SYMRSVDWORD */
    input  wire          abort,
    /* verilator lint_on SYMRSVDWORD */
    input  wire [PW:0]   cfg_npos,
    input  wire [CW-1:0] cfg_step_int,
    input  wire [31:0]   cfg_step_frac,
    input  wire [31:0]   cfg_settle,
    input  wire [NW-1:0] cfg_window,
    input  wire [15:0]   cfg_step_half,
    input  wire [15:0]   cfg_stable,
    input  wire [31:0]   cfg_timeout,
    input  wire [WINW:0] cfg_static_windows,
    input  wire [CW-1:0] enc_count,
    input  wire          enc_moved,
    input  wire          enc_illegal,
    input  wire [1:0]    pos_events,    // more per-position events, flagged like enc_illegal
    input  wire          integ_busy,
    input  wire          integ_win_end, // the integrator took a window's last sample

    output reg           step,
    output wire          dir,
    output reg           integ_start,
    output wire [NW-1:0] integ_nsamp,
    output wire [WINW:0] integ_nwin,
    output wire          integ_stop,
    output reg  [15:0]   pos_index,
    output reg  [CW-1:0] pos_count,
    output reg  [15:0]   pos_flags,
    output wire          busy,
    output reg           done,
    output reg           timeout_err,
    output reg           aborted,
    output reg           acc_clear,
    output reg           acc_finish,
    output wire          recording,     // a static recording runs
    // extra status outputs
    output wire [CW-1:0] target,        // current position's target count
    output wire          in_position    // settling or acquiring the current position
);

    localparam [2:0] S_IDLE   = 3'd0,   // no seek
                     S_MOVE   = 3'd1,   // arrival check (entry of a position)
                     S_HIGH   = 3'd2,   // step high
                     S_LOW    = 3'd3,   // step low; arrival check at its end
                     S_STABLE = 3'd4,   // waiting for the encoder to rest
                     S_SETTLE = 3'd5,   // settling
                     S_ACQ    = 3'd6,   // acquiring, until the record is taken
                     S_STATIC = 3'd7;   // a static recording: windows back to back

    localparam integer  CPR_I  = CPR;              // CPR as a 32-bit integer
    localparam integer  CPR2_I = 2 * CPR;          // 2 CPR
    localparam integer  HALF_I = (CPR + 1) / 2;    // d >= CPR/2  <=>  d >= ceil(CPR/2)
    localparam [CW+1:0] CPR_X  = CPR_I[CW+1:0];    // CPR, CW + 2 bits
    localparam [CW+1:0] CPR_X2 = CPR2_I[CW+1:0];   // 2 CPR, CW + 2 bits

    reg [2:0]    state;
    wire [2:0]   pos_ev = {pos_events, enc_illegal};
    reg [CW-1:0] t_int;          // T = t_int . t_frac, 0 <= t_int < CPR
    reg [31:0]   t_frac;
    reg [CW-1:0] step_int;       // cfg_step_int, latched at start
    reg [31:0]   step_frac;      // cfg_step_frac, latched at start
    reg [PW:0]   npos;           // cfg_npos, latched at start
    reg [15:0]   step_timer;     // clocks left of the step's high or low half
    reg [16:0]   quiet1;         // min(quiet + 1, 2^17 - 1), quiet = consecutive edges with
                                 // enc_moved low before this one (saturating)
    reg [31:0]   settle_cnt;     // clocks settled
    reg [31:0]   move_cnt;       // edges of this position's move, the current one included
    reg          acq_first;      // the edge right after integ_start

    assign dir         = 1'b1;
    assign integ_nsamp = cfg_window;
    assign recording   = (state == S_STATIC);
    assign integ_nwin  = recording ? cfg_static_windows : {{WINW{1'b0}}, 1'b1};
    assign integ_stop  = recording && abort;
    assign busy        = (state != S_IDLE);
    assign target      = t_int;
    assign in_position = (state == S_SETTLE) || (state == S_ACQ);

    // Arrival: d = (target - enc_count) mod CPR is 0 or >= CPR/2 (d >= HALF = ceil(CPR/2)),
    // i.e. enc_count lies in the circular interval [t, t + WA] mod CPR, WA = CPR - HALF.
    // Its end t_hi = (t + WA) mod CPR and whether it wraps (t + WA >= CPR <=> t >= HALF) are
    // registers set with t_int, so the test is two compares of enc_count, no subtraction:
    //   no wrap: t <= c <= t_hi;  wrap: c >= t or c <= t_hi.
    localparam integer  WA_I = CPR - HALF_I;           // the arrival interval's length - 1
    localparam [CW-1:0] WA   = WA_I[CW-1:0];           // the same, CW bits
    localparam [CW-1:0] HALF_C = HALF_I[CW-1:0];       // ceil(CPR/2), CW bits
    reg  [CW-1:0] t_hi;          // end of the target's arrival interval, (t + WA) mod CPR
    reg           t_wrap;        // the interval wraps (t >= HALF)
    wire          c_ge_t  = enc_count >= t_int;
    wire          c_le_hi = enc_count <= t_hi;
    wire          arrived = t_wrap ? (c_ge_t || c_le_hi) : (c_ge_t && c_le_hi);
    // (t_hi, t_wrap) of a target t: t - HALF when t >= HALF (wraps), else t + WA
    wire          start_wrap = enc_count >= HALF_C;
    wire [CW-1:0] start_hi   = start_wrap ? enc_count - HALF_C : enc_count + WA;
    reg  [CW-1:0] adv_hi;        // t_hi and t_wrap of the target after the advance
    reg           adv_wrap;

    wire [15:0] half    = (cfg_step_half == 16'd0) ? 16'd1 : cfg_step_half;

    // Stability: quiet_now = consecutive edges, this one included, with enc_moved low.
    // quiet1 is kept one ahead in a register, so neither needs an increment in the clock.
    wire [16:0] quiet_now = enc_moved ? 17'd0 : quiet1;
    wire        stable_ok = enc_moved ? (cfg_stable == 16'd0) : (quiet1 >= {1'b0, cfg_stable});

    wire        time_up   = (cfg_timeout != 32'd0) && (move_cnt >= cfg_timeout);

    // Next target: T + step mod CPR . 2^32 (t_int < CPR, step_int < 2^CW < 2 CPR), computed
    // continuously in three register stages (one add or compare-subtract each, for timing):
    // T and the step change only at start and at the advance, and the next advance is at
    // least 5 clocks later (MOVE, STABLE, SETTLE, ACQ twice), so adv_int / adv_frac (and
    // adv_hi / adv_wrap, one stage later) are then exact.
    reg  [32:0]   frac_sum;      // stage 1: t_frac + step_frac, with the carry
    reg  [CW+1:0] int_part;      // stage 1: t_int + step_int
    reg  [CW+1:0] int_sum;       // stage 2: int_part + the carry
    reg  [31:0]   frac_sum_r;    // stage 2: frac_sum's fraction one clock later
    reg  [CW-1:0] adv_int;       // stage 3: the target after the advance, int_sum mod CPR
    reg  [31:0]   adv_frac;      // ... and its fraction
    /* verilator lint_off UNUSEDSIGNAL */
    wire [CW+1:0] int_mod  = (int_sum >= CPR_X2) ? int_sum - CPR_X2
                           : (int_sum >= CPR_X)  ? int_sum - CPR_X : int_sum;
    /* verilator lint_on UNUSEDSIGNAL */
    always @(posedge clk) begin
        frac_sum   <= {1'b0, t_frac} + {1'b0, step_frac};
        int_part   <= {2'b00, t_int} + {2'b00, step_int};
        int_sum    <= int_part + {{(CW+1){1'b0}}, frac_sum[32]};
        frac_sum_r <= frac_sum[31:0];
        adv_int    <= int_mod[CW-1:0];
        adv_frac   <= frac_sum_r;
        adv_wrap   <= adv_int >= HALF_C;
        adv_hi     <= (adv_int >= HALF_C) ? adv_int - HALF_C : adv_int + WA;
    end

    wire [16:0] pos_index_inc = {1'b0, pos_index} + 1'b1;
    // registered: pos_index and npos change only at start / the advance, >= 5 clocks before
    // the next advance reads it
    reg         last_pos;
    always @(posedge clk) last_pos <= (pos_index_inc >= {{(16-PW){1'b0}}, npos});

    always @(posedge clk) begin
        if (rst) begin
            quiet1      <= 17'd1;
            state       <= S_IDLE;
            step        <= 1'b0;
            integ_start <= 1'b0;
            pos_index   <= 16'd0;
            pos_count   <= {CW{1'b0}};
            pos_flags   <= 16'd0;
            done        <= 1'b0;
            timeout_err <= 1'b0;
            aborted     <= 1'b0;
            acc_clear   <= 1'b0;
            acc_finish  <= 1'b0;
            t_int       <= {CW{1'b0}};
            t_hi        <= WA;
            t_wrap      <= 1'b0;
            t_frac      <= 32'd0;
            step_int    <= {CW{1'b0}};
            step_frac   <= 32'd0;
            npos        <= {(PW+1){1'b0}};
            step_timer  <= 16'd0;
            settle_cnt  <= 32'd0;
            move_cnt    <= 32'd1;
            acq_first   <= 1'b0;
        end else begin
            quiet1      <= (quiet_now == 17'h1FFFF) ? quiet_now : quiet_now + 1'b1;
            integ_start <= 1'b0;
            acc_clear   <= 1'b0;
            acc_finish  <= 1'b0;
            // the current position's ILLEGAL flag (cleared where a position starts)
            if (state != S_IDLE)
                pos_flags[3:1] <= pos_flags[3:1] | pos_ev;

            if (state == S_IDLE) begin
                if (start) begin
                    done        <= 1'b0;
                    timeout_err <= 1'b0;
                    aborted     <= 1'b0;
                    acc_clear   <= 1'b1;
                    t_int       <= enc_count;
                    t_hi        <= start_hi;
                    t_wrap      <= start_wrap;
                    t_frac      <= 32'h8000_0000;
                    step_int    <= cfg_step_int;
                    step_frac   <= cfg_step_frac;
                    npos        <= cfg_npos;
                    pos_index   <= 16'd0;
                    pos_flags   <= {12'd0, pos_ev, 1'b0};
                    move_cnt    <= 32'd1;
                    if (cfg_npos == {(PW+1){1'b0}}) begin
                        done  <= 1'b1;
                    end else begin
                        state <= S_MOVE;
                    end
                end else if (record) begin
                    done        <= 1'b0;
                    timeout_err <= 1'b0;
                    aborted     <= 1'b0;
                    pos_index   <= 16'd0;
                    pos_count   <= enc_count;
                    pos_flags   <= {12'd0, pos_ev, 1'b0};
                    if (cfg_static_windows == {(WINW+1){1'b0}}) begin
                        done        <= 1'b1;
                    end else begin
                        integ_start <= 1'b1;
                        acq_first   <= 1'b1;
                        state       <= S_STATIC;
                    end
                end
            end else if (abort) begin
                state   <= S_IDLE;
                step    <= 1'b0;
                done    <= 1'b1;
                aborted <= 1'b1;
            end else begin
                case (state)
                    S_MOVE, S_HIGH, S_LOW, S_STABLE: begin
                        move_cnt <= move_cnt + 1'b1;
                        // in position this edge?
                        if (state == S_STABLE && stable_ok) begin
                            state      <= S_SETTLE;
                            settle_cnt <= 32'd0;
                        end else if (time_up) begin
                            state       <= S_IDLE;
                            step        <= 1'b0;
                            done        <= 1'b1;
                            timeout_err <= 1'b1;
                        end else begin
                            case (state)
                                S_HIGH: begin
                                    if (step_timer == 16'd0) begin
                                        step       <= 1'b0;
                                        step_timer <= half - 1'b1;
                                        state      <= S_LOW;
                                    end else begin
                                        step_timer <= step_timer - 1'b1;
                                    end
                                end
                                S_MOVE, S_LOW: begin
                                    if (state == S_LOW && step_timer != 16'd0) begin
                                        step_timer <= step_timer - 1'b1;
                                    end else if (arrived) begin
                                        state <= S_STABLE;
                                    end else begin
                                        step       <= 1'b1;
                                        step_timer <= half - 1'b1;
                                        state      <= S_HIGH;
                                    end
                                end
                                default: ;   // S_STABLE: keep waiting
                            endcase
                        end
                    end
                    S_SETTLE: begin
                        if (settle_cnt >= cfg_settle) begin
                            integ_start <= 1'b1;
                            pos_count   <= enc_count;
                            acq_first   <= 1'b1;
                            state       <= S_ACQ;
                        end else begin
                            settle_cnt <= settle_cnt + 1'b1;
                        end
                    end
                    S_ACQ: begin
                        acq_first <= 1'b0;
                        if (!acq_first && !integ_busy) begin
                            if (last_pos) begin
                                state      <= S_IDLE;
                                done       <= 1'b1;
                                acc_finish <= 1'b1;
                            end else begin
                                t_int     <= adv_int;
                                t_hi      <= adv_hi;
                                t_wrap    <= adv_wrap;
                                t_frac    <= adv_frac;
                                pos_index <= pos_index_inc[15:0];
                                pos_flags <= {12'd0, pos_ev, 1'b0};
                                move_cnt  <= 32'd1;
                                state     <= S_MOVE;
                            end
                        end else if (enc_moved) begin
                            pos_flags[0] <= 1'b1;
                        end
                    end
                    S_STATIC: begin
                        acq_first <= 1'b0;
                        if (!acq_first && !integ_busy) begin
                            state <= S_IDLE;
                            done  <= 1'b1;
                        end else if (integ_win_end) begin   // the next window's flags
                            pos_index <= pos_index_inc[15:0];
                            pos_flags <= {12'd0, pos_ev, enc_moved};
                        end else if (enc_moved) begin
                            pos_flags[0] <= 1'b1;
                        end
                    end
                    default: state <= S_IDLE;
                endcase
            end
        end
    end

endmodule

`default_nettype wire
