// SPDX-License-Identifier: Apache-2.0
// window_integrator: on `start`, integrates windows of exactly n_samples samples, one record
// each: N, sum y, sum y^2, min, max, saturated and out-of-range counts, time stamp, encoder
// count at the window's centre and encoder spread over the window. cfg_nwin windows follow
// one another with no gap: every sample beat after the start belongs to exactly one window
// until the last one is full (or `stop`).
//
// Protocol. start (pulse) while idle arms it and latches n_samples, cfg_nwin and cfg_limit;
// start while busy is ignored. The sample beats (s_axis_tvalid) after the start clock (a
// beat in the start clock itself is not taken) are the windows' samples: beats 0 .. N-1 the
// first window's (its samples 0 .. N-1), beats N .. 2N-1 the second's, and so on, for
// W = cfg_nwin windows (0 and 1 both give one window: the single-window protocol below is
// exactly that of W = 1). tag_in is sampled with each window's last sample (with the start
// for n_samples = 0, which gives one record with N = 0 at once, whatever cfg_nwin). Each
// window's record is then presented on m_axis (valid/ready), every field held stable until
// accepted, while the next window is already being integrated: the accumulators and the
// output registers are separate (a double buffer). win_end pulses with each window's last
// sample (the sample-accounting boundary, kept or not). busy = armed, acquiring, or a record
// completing or waiting; it is high combinationally with the start pulse and falls in the
// clock after the last record beat is accepted (or after the last window's end, when that
// window's record was dropped and the slot is empty). Samples arriving while not acquiring
// are ignored (a sample stream cannot stall).
// Drops. A window whose last sample arrives while the output slot is not free (a record on
// m_axis, even one accepted in that clock, or one still completing: ended 1 or 2 clocks
// before) is dropped: no record, win_drop pulses with win_end, and the next record
// that does go out has m_axis_gap = 1 ("windows were dropped before this one"; 0 otherwise,
// and for the first record after a start unless its own predecessors were dropped). The
// sample accounting is unchanged by a drop (the next window starts with the next beat), and
// nothing stalls. So records leave at most one per 4 clocks (windows of N >= 4 samples on
// consecutive clocks, m_axis_tready high, lose none); in practice the windows are far longer
// than the record path's cycle and nothing is dropped unless the consumer stalls. The rule
// does not look at m_axis_tready in the clock of the window's end: the ready of the record
// path downstream (a chain of combinational readies) then reaches no register enable here.
// stop (pulse) while acquiring ends the acquisition at once: the window in progress (beats
// since the last window's end, a beat in the stop clock included) is discarded without a
// record or a win_end; records of windows that ended before still go out. stop while not
// acquiring does nothing.
// Timing: m_axis_tvalid rises SQ_LAT + 1 = 3 clocks after a window's last sample's clock (1
// clock after the start for N = 0); one sample per clock, back to back, also across window
// boundaries; the next start is taken from the clock after busy falls. All record logic is
// one register stage except the encoder spread (c - c_first, its wrap into d, then min/max d:
// three stages, the last at the same edge as the last square, for 100 MHz on ECP5), the
// out-of-range count (|y| > limit registered, counted the clock after the take) and y^2,
// which has a SQ_LAT = 2 stage pipeline (half-word partial products, then their sum) before
// its accumulator, for timing (the whole square and its 67-bit accumulation in one clock
// made 55 MHz on ECP5). Each sample carries its window's first / last marks down these
// pipelines, so a window's late fields (oor at +1, sumsq and spread at +2 clocks) are its
// own even when the next window's first sample follows on the next clock: each field is
// moved into its output register once its own pipeline has completed the window (tag and
// gap with the last sample; sum, min, max, sat, tstamp, count from their accumulators and
// oor one clock later; sumsq and the spread's extremes two clocks later, with
// m_axis_tvalid).
//
// Record fields (formats in docs/fixed-point.md):
//   m_axis_nsamp  u(NW)   N (the same for every window of a start).
//   m_axis_sum    s(SW)   sum y, SW = DW + NW; cannot overflow for any N at full scale.
//   m_axis_sumsq  u(QW)   sum y^2, QW = 2 DW - 1 + NW; cannot overflow either.
//   m_axis_min    s(DW)   smallest sample; 2^(DW-1) - 1 (the largest code) for N = 0.
//   m_axis_max    s(DW)   largest sample; -2^(DW-1) (the smallest code) for N = 0.
//   m_axis_sat    u(NW)   samples with s_axis_tuser = 1 (saturated at the ADC front end).
//   m_axis_oor    u(NW)   samples out of range: |y| > L, L = cfg_limit (unsigned) latched
//                         at the start, i.e. y > L or y < -L. So L = 0: every y != 0;
//                         L = 2^(DW-1) - 1: only y = -2^(DW-1) (the positive side can
//                         never exceed it); L >= 2^(DW-1): never.
//   m_axis_tstamp u(TSW)  the free-running sample counter at the window's first sample:
//                         the number of s_axis_tvalid beats since reset before that
//                         sample's clock (acquiring or not), mod 2^TSW; for N = 0, the
//                         number of beats before the start clock. Window k + 1 of a start
//                         has exactly the stamp of window k plus N.
//   m_axis_count  u(CW)   enc_count in the clock of sample floor(N/2) (0-based): the
//                         centre for odd N, the later of the two middle samples for even
//                         N; for N = 0, enc_count in the start clock.
//   m_axis_spread u(CW)   max d - min d over the samples, d = (c - c_first) mod CPR read
//                         as a signed value in (-CPR/2, CPR/2], c = enc_count with each
//                         sample, c_first the one with sample 0 (so d = 0 there): at rest
//                         0, a wrap CPR-1 <-> 0 is a step of 1. 0 for N = 0 and N = 1.
//                         At most CPR - 1. enc_count must be < CPR.
//   m_axis_gap    u1      windows of this start were dropped since the previous record.
// The counts sat and oor are at most N < 2^NW: they cannot overflow. cfg_nwin is u(WINW+1),
// 0 .. 2^WINW windows (a larger value gives ((cfg_nwin - 1) mod 2^WINW) + 1).
//
// Ports: clk, rst (synchronous, active high); start, n_samples, cfg_nwin, tag_in, cfg_limit
// (control, sampled at the start except tag_in), stop; busy, win_end, win_drop (pulses,
// combinational in the clock of the window's last sample); s_axis_tvalid/tdata/tuser
// (sample stream, no tready); enc_count (live encoder count, u(CW)); m_axis_* (record,
// valid/ready).
`default_nettype none

module window_integrator #(
    parameter DW   = 24,                // sample width, bits (signed)
    parameter NW   = 20,                // width of N: 0 .. 2^NW - 1 samples per window
    parameter TW   = 48,                // tag width, bits (opaque, passed through)
    parameter CPR  = 460800,            // encoder counts per revolution, >= 2
    parameter TSW  = 48,                // time stamp width, bits (sample counter mod 2^TSW)
    parameter WINW = 20,                // windows per start up to 2^WINW (cfg_nwin: WINW + 1 bits)
    parameter SW   = DW + NW,           // sum y width; derived, do not override
    parameter QW   = 2 * DW - 1 + NW,   // sum y^2 width; derived, do not override
    parameter CW   = $clog2(CPR)        // encoder count width; derived, do not override
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 start,
    input  wire [NW-1:0]        n_samples,
    input  wire [WINW:0]        cfg_nwin,
    input  wire [TW-1:0]        tag_in,
    input  wire [DW-1:0]        cfg_limit,
    input  wire                 stop,
    output wire                 busy,
    output wire                 win_end,
    output wire                 win_drop,

    input  wire                 s_axis_tvalid,
    input  wire signed [DW-1:0] s_axis_tdata,
    input  wire                 s_axis_tuser,
    input  wire [CW-1:0]        enc_count,

    output reg                  m_axis_tvalid,
    input  wire                 m_axis_tready,
    output reg  [NW-1:0]        m_axis_nsamp,
    output reg  signed [SW-1:0] m_axis_sum,
    output reg  [QW-1:0]        m_axis_sumsq,
    output reg  [TW-1:0]        m_axis_tag,
    output reg  signed [DW-1:0] m_axis_min,
    output reg  signed [DW-1:0] m_axis_max,
    output reg  [NW-1:0]        m_axis_sat,
    output reg  [NW-1:0]        m_axis_oor,
    output reg  [TSW-1:0]       m_axis_tstamp,
    output reg  [CW-1:0]        m_axis_count,
    output wire [CW-1:0]        m_axis_spread,
    output reg                  m_axis_gap
);

    localparam signed [DW-1:0] YMIN = {1'b1, {(DW-1){1'b0}}};   // smallest code, -2^(DW-1)
    localparam signed [DW-1:0] YMAX = {1'b0, {(DW-1){1'b1}}};   // largest code, 2^(DW-1) - 1

    // Encoder differences: c - c_first is in (-CPR, CPR) and CPR <= 2^CW, so CW + 2 bits
    // (signed) hold it and it +- CPR.
    localparam integer EW         = CW + 2;              // width of the differences, signed
    localparam integer CPR_I      = CPR;                 // CPR as a 32-bit integer
    localparam integer HALF_LO_I  = CPR / 2;             // floor(CPR/2)
    localparam integer NHALF_HI_I = -((CPR + 1) / 2);    // -ceil(CPR/2)
    localparam signed [EW-1:0] CPR_E    = CPR_I[EW-1:0];        // CPR, s(EW)
    localparam signed [EW-1:0] HALF_LO  = HALF_LO_I[EW-1:0];    // floor(CPR/2), s(EW)
    localparam signed [EW-1:0] NHALF_HI = NHALF_HI_I[EW-1:0];   // -ceil(CPR/2), s(EW)

    reg            acq;               // acquiring: a window is open
    reg [NW-1:0]   remaining;         // samples still to take in this window, >= 1 while acq
    reg [NW-1:0]   centre_rem;        // remaining at sample floor(N/2): N - floor(N/2)
    reg            first;             // the next sample taken is a window's sample 0
    reg [WINW-1:0] win_left;          // windows after the one being acquired
    reg [DW-1:0]   limit;             // L, cfg_limit latched at the start
    reg signed [DW+1:0] nlimit;       // -limit, latched with it
    reg [TSW-1:0]  tsc;               // free-running sample counter
    reg [CW-1:0]   c_first;           // enc_count with the window's sample 0
    reg            gap_pending;       // a window was dropped since the last record kept

    // The window being acquired (the first half of the double buffer; m_axis_* the second).
    reg signed [SW-1:0] acc_sum;
    reg [QW-1:0]        acc_sumsq;
    reg signed [DW-1:0] acc_min, acc_max;
    reg [NW-1:0]        acc_sat, acc_oor;
    reg [TSW-1:0]       acc_tstamp;   // tsc at sample 0
    reg [CW-1:0]        acc_count;    // enc_count at sample floor(N/2)
    reg signed [EW-1:0] acc_dmin, acc_dmax;   // extremes of d; both 0 from sample 0 on
    reg [CW-1:0]        out_dmin, out_dmax;   // ... of the record on m_axis, their low CW
                                              // bits (all the spread needs)

    // y^2 in two pipeline stages. y = yh 2^LO + yl, yh = y[DW-1:LO] signed, yl = y[LO-1:0]
    // unsigned: y^2 = yh^2 2^(2 LO) + yh yl 2^(LO+1) + yl^2 (each product fits one 18x18
    // multiplier for DW <= 34). Stage 1 registers the three products, stage 2 their sum.
    // y^2 is non-negative and <= 2^(2 DW - 2), so the low 2 DW - 1 bits hold it exactly.
    localparam integer LO = DW / 2;      // width of yl
    localparam integer HI = DW - LO;     // width of yh
    wire signed [HI-1:0] yh   = s_axis_tdata[DW-1:LO];
    wire        [LO-1:0] yl   = s_axis_tdata[LO-1:0];
    wire signed [LO:0]   yl_x = {1'b0, yl};                // yl as a signed operand

    reg signed [2*HI-1:0] p_hh;
    reg signed [DW:0]     p_hl;
    reg        [2*LO-1:0] p_ll;
    reg        [2*DW-2:0] sq;

    wire signed [2*DW:0] hh_x = {{(2*DW+1-2*HI){p_hh[2*HI-1]}}, p_hh};
    wire signed [2*DW:0] hl_x = {{(DW){p_hl[DW]}}, p_hl};
    wire signed [2*DW:0] ll_x = {{(2*DW+1-2*LO){1'b0}}, p_ll};
    // The bits above 2 DW - 2 are 0 (the sum is y^2); only the low ones are kept.
    /* verilator lint_off UNUSEDSIGNAL */
    wire signed [2*DW:0] sq_sum = (hh_x <<< (2 * LO)) + (hl_x <<< (LO + 1)) + ll_x;
    /* verilator lint_on UNUSEDSIGNAL */

    always @(posedge clk) begin
        p_hh <= yh * yh;
        p_hl <= yh * yl_x;
        p_ll <= yl * yl;
        sq   <= sq_sum[2*DW-2:0];
    end

    wire signed [SW-1:0]   y_ext   = {{NW{s_axis_tdata[DW-1]}}, s_axis_tdata};
    wire [QW-1:0]          sq_ext  = {{NW{1'b0}}, sq};          // y^2 of take_r2's sample

    // |y| > L  <=>  y > L (y >= 0) or y < -L (y < 0): two compares of y against registers,
    // no negation of y in the clock (timing).
    wire signed [DW+1:0] y_x     = {{2{s_axis_tdata[DW-1]}}, s_axis_tdata};   // y, s(DW + 2)
    wire signed [DW+1:0] limit_x = {2'b00, limit};                          // L, s(DW + 2)
    wire          oor = s_axis_tdata[DW-1] ? (y_x < nlimit) : (y_x > limit_x);
    reg           oor_r;                  // oor one clock later (of the sample just taken)

    // d = (c - c_first) mod CPR in (-CPR/2, CPR/2]: diff > floor(CPR/2) <=> 2 diff > CPR;
    // diff <= -ceil(CPR/2) <=> 2 diff <= -CPR.
    // Pipelined over the two clocks after a take (the last lands with the last square):
    // diff_r = c - c_first at the take, d_r its wrapped value, then the extremes.
    reg  signed [EW-1:0] diff_r, d_r;
    wire signed [EW-1:0] diff = $signed({2'b00, enc_count}) - $signed({2'b00, c_first});
    wire signed [EW-1:0] d    = (diff_r > HALF_LO)  ? diff_r - CPR_E :
                                (diff_r <= NHALF_HI) ? diff_r + CPR_E : diff_r;

    // Each taken sample's marks, down the pipelines: taken, its window's sample 0, the last
    // sample of a window whose record is kept. Stage _r: oor; stage _r2: y^2 and d.
    wire take = acq && s_axis_tvalid && !stop;
    wire last = (remaining == {{(NW-1){1'b0}}, 1'b1});
    reg  take_r, take_r2, first_r, first_r2, keep_r, keep_r2;
    // The output slot is free for a record whose window ends now: nothing completing (a
    // kept window that ended 1 or 2 clocks ago) and nothing on m_axis (for timing, not even
    // a record that leaves in this clock).
    wire slot_free = !keep_r && !keep_r2 && !m_axis_tvalid;
    wire keep      = take && last && slot_free;

    assign win_end  = take && last;
    assign win_drop = win_end && !slot_free;
    // idle: nothing acquired, completing or waiting; a start is taken only then
    wire idle     = !acq && !keep_r && !keep_r2 && !m_axis_tvalid;
    wire start_go = start && idle;
    assign busy     = start || !idle;
    // dmax - dmin is in [0, CPR - 1] < 2^CW, so the low CW bits give it exactly.
    assign m_axis_spread = out_dmax - out_dmin;

    // Next values of the accumulators; a window's sample 0 starts them afresh, so the next
    // window follows with no clock between. The _r and _r2 ones belong to the samples in
    // those stages.
    wire signed [SW-1:0] acc_sum_next    = (first ? {SW{1'b0}} : acc_sum) + y_ext;
    wire signed [DW-1:0] acc_min_next    = (first || s_axis_tdata < acc_min) ? s_axis_tdata
                                                                             : acc_min;
    wire signed [DW-1:0] acc_max_next    = (first || s_axis_tdata > acc_max) ? s_axis_tdata
                                                                             : acc_max;
    wire [NW-1:0]        acc_sat_next    = (first ? {NW{1'b0}} : acc_sat) +
                                           {{(NW-1){1'b0}}, s_axis_tuser};
    wire [TSW-1:0]       acc_tstamp_next = first ? tsc : acc_tstamp;
    wire [CW-1:0]        acc_count_next  = (remaining == centre_rem) ? enc_count : acc_count;
    wire [NW-1:0]        acc_oor_next    = (first_r ? {NW{1'b0}} : acc_oor) +
                                           {{(NW-1){1'b0}}, oor_r};
    wire [QW-1:0]        acc_sumsq_next  = (first_r2 ? {QW{1'b0}} : acc_sumsq) + sq_ext;
    wire signed [EW-1:0] acc_dmin_next   = first_r2 ? {EW{1'b0}} :
                                           (d_r < acc_dmin) ? d_r : acc_dmin;
    wire signed [EW-1:0] acc_dmax_next   = first_r2 ? {EW{1'b0}} :
                                           (d_r > acc_dmax) ? d_r : acc_dmax;

    always @(posedge clk) begin
        if (rst)
            tsc <= {TSW{1'b0}};
        else if (s_axis_tvalid)
            tsc <= tsc + 1'b1;
    end

    always @(posedge clk) begin
        if (rst) begin
            take_r   <= 1'b0;
            take_r2  <= 1'b0;
            first_r  <= 1'b0;
            first_r2 <= 1'b0;
            keep_r   <= 1'b0;
            keep_r2  <= 1'b0;
        end else begin
            take_r   <= take;
            take_r2  <= take_r;
            first_r  <= first;
            first_r2 <= first_r;
            keep_r   <= keep;
            keep_r2  <= keep_r;
        end
        oor_r  <= oor;
        diff_r <= diff;
        d_r    <= d;
    end

    // The window being acquired.
    always @(posedge clk) begin
        if (rst) begin
            acq         <= 1'b0;
            remaining   <= {NW{1'b0}};
            centre_rem  <= {NW{1'b0}};
            first       <= 1'b0;
            win_left    <= {WINW{1'b0}};
            limit       <= {DW{1'b0}};
            nlimit      <= {(DW + 2){1'b0}};
            c_first     <= {CW{1'b0}};
            gap_pending <= 1'b0;
            acc_sum     <= {SW{1'b0}};
            acc_sumsq   <= {QW{1'b0}};
            acc_min     <= YMAX;
            acc_max     <= YMIN;
            acc_sat     <= {NW{1'b0}};
            acc_oor     <= {NW{1'b0}};
            acc_tstamp  <= {TSW{1'b0}};
            acc_count   <= {CW{1'b0}};
            acc_dmin    <= {EW{1'b0}};
            acc_dmax    <= {EW{1'b0}};
        end else begin
            if (take_r)
                acc_oor <= acc_oor_next;
            if (take_r2) begin
                acc_sumsq <= acc_sumsq_next;
                acc_dmin  <= acc_dmin_next;
                acc_dmax  <= acc_dmax_next;
            end
            if (start_go) begin
                limit       <= cfg_limit;
                nlimit      <= -$signed({2'b00, cfg_limit});
                remaining   <= n_samples;
                centre_rem  <= n_samples - (n_samples >> 1);
                first       <= 1'b1;
                win_left    <= (cfg_nwin == {(WINW + 1){1'b0}}) ? {WINW{1'b0}}
                                                                : cfg_nwin[WINW-1:0] - 1'b1;
                gap_pending <= 1'b0;
                acq         <= n_samples != {NW{1'b0}};
            end else if (acq) begin
                if (stop) begin
                    acq <= 1'b0;
                end else if (take) begin
                    acc_sum    <= acc_sum_next;
                    acc_min    <= acc_min_next;
                    acc_max    <= acc_max_next;
                    acc_sat    <= acc_sat_next;
                    acc_tstamp <= acc_tstamp_next;
                    acc_count  <= acc_count_next;
                    first      <= 1'b0;
                    if (first)
                        c_first <= enc_count;
                    remaining  <= remaining - 1'b1;
                    if (last) begin
                        if (!slot_free)
                            gap_pending <= 1'b1;
                        else
                            gap_pending <= 1'b0;
                        if (win_left == {WINW{1'b0}}) begin
                            acq <= 1'b0;
                        end else begin
                            win_left  <= win_left - 1'b1;
                            remaining <= m_axis_nsamp;
                            first     <= 1'b1;
                        end
                    end
                end
            end
        end
    end

    // The output slot: each field moves in at the edge its pipeline completes the window.
    always @(posedge clk) begin
        if (rst) begin
            m_axis_tvalid <= 1'b0;
            m_axis_nsamp  <= {NW{1'b0}};
            m_axis_sum    <= {SW{1'b0}};
            m_axis_sumsq  <= {QW{1'b0}};
            m_axis_tag    <= {TW{1'b0}};
            m_axis_min    <= YMAX;
            m_axis_max    <= YMIN;
            m_axis_sat    <= {NW{1'b0}};
            m_axis_oor    <= {NW{1'b0}};
            m_axis_tstamp <= {TSW{1'b0}};
            m_axis_count  <= {CW{1'b0}};
            m_axis_gap    <= 1'b0;
            out_dmin      <= {CW{1'b0}};
            out_dmax      <= {CW{1'b0}};
        end else begin
            if (m_axis_tvalid && m_axis_tready)
                m_axis_tvalid <= 1'b0;
            if (start_go) begin
                m_axis_nsamp <= n_samples;
                if (n_samples == {NW{1'b0}}) begin   // the empty window's record, at once
                    m_axis_sum    <= {SW{1'b0}};
                    m_axis_sumsq  <= {QW{1'b0}};
                    m_axis_min    <= YMAX;
                    m_axis_max    <= YMIN;
                    m_axis_sat    <= {NW{1'b0}};
                    m_axis_oor    <= {NW{1'b0}};
                    m_axis_tstamp <= tsc;
                    m_axis_count  <= enc_count;
                    m_axis_tag    <= tag_in;
                    m_axis_gap    <= 1'b0;
                    out_dmin      <= {CW{1'b0}};
                    out_dmax      <= {CW{1'b0}};
                    m_axis_tvalid <= 1'b1;
                end
            end
            if (keep) begin
                m_axis_tag    <= tag_in;
                m_axis_gap    <= gap_pending;
            end
            // One clock after the window's last sample its accumulators hold its final
            // values (a next window's sample 0 in this clock changes them only at its end),
            // so these fields move register to register, no compare or add before them.
            if (keep_r) begin
                m_axis_sum    <= acc_sum;
                m_axis_min    <= acc_min;
                m_axis_max    <= acc_max;
                m_axis_sat    <= acc_sat;
                m_axis_tstamp <= acc_tstamp;
                m_axis_count  <= acc_count;
                m_axis_oor    <= acc_oor_next;
            end
            if (keep_r2) begin
                m_axis_sumsq  <= acc_sumsq_next;
                out_dmin      <= acc_dmin_next[CW-1:0];
                out_dmax      <= acc_dmax_next[CW-1:0];
                m_axis_tvalid <= 1'b1;
            end
        end
    end

endmodule

`default_nettype wire
