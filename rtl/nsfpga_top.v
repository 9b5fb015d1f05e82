// SPDX-License-Identifier: Apache-2.0
`default_nettype none
// nsfpga_top: the north-finder core, pins only.
//
// Encoder A/B/Z -> quad_decoder (glitch filter, 4x decoding, homing and index check);
// the gyro ADC -> a front end chosen by ADC_FRONTEND (0: adc_spi, a 24-bit SPI ADC with
// data-ready; 1: sd_adc_rx + cic_decimator, a 1-bit sigma-delta modulator clocked by the
// FPGA) -> window_integrator, which the sequencer starts once per position after indexing
// the turntable (step/dir) and settling, or once for a static recording (CTRL.RECORD: the
// turntable held, STATIC_WINDOWS windows back to back, every sample in exactly one window;
// their records carry FLAG_STATIC, and FLAG_DROPPED after a window the full record path
// had to drop). Each window's record (packed by record_pack in the
// layout rtl/nsfpga_record.vh, generated from regmap/nsfpga.rdl) goes through
// count_to_angle (encoder count to angle) to bp_engine, which adds its residual against the
// loaded BP network (bp_infer) and sends it both to the record FIFO (read by the host) and
// to the seek accumulator (CORDIC rotation of the window sum by the encoder angle,
// then the vectoring that gives the on-chip heading; a static recording's records go to the
// FIFO only). On CTRL.BP_SWEEP the engine feeds the
// accumulator the network's outputs over an angle grid instead (the BP heading). The host
// reaches the register file through uart_rx -> frame_rx -> reg_bridge -> uart_tx. One clock
// domain; every pin input is synchronised in its block.
// Formats: docs/fixed-point.md. Registers: docs/register-map.md. Latency: each block's
// (docs/architecture.md); the top adds no register between them.
module nsfpga_top #(
    parameter CLK_HZ       = 50_000_000,   // core clock, Hz (register CLK_HZ, timing resets)
    parameter CLKS_PER_BIT = 434,          // UART clocks per bit (CLK_HZ / baud, rounded)
    parameter CPR          = 460800,       // encoder counts per revolution (4x decoded)
    parameter DW           = 24,           // ADC sample width, bits (signed)
    parameter NW           = 20,           // window length width: N <= 2^NW - 1 samples
    parameter G            = 24,           // accumulator guard bits (S rotated as S << G)
    parameter ITER         = 40,           // accumulator CORDIC micro-rotations
    parameter ZW           = 56,           // accumulator CORDIC angle width, bits, 32 .. 64
    parameter PW           = 12,           // up to 2^PW positions per seek (records accumulated)
    parameter WINW         = 20,           // up to 2^WINW windows per static recording
    parameter ADC_FS_UV    = 10_000_000,   // ADC full scale, microvolts (register ADC_FS_UV)
    parameter FIFO_DEPTH   = 16,           // record FIFO depth, records (a power of two)
    parameter FRAME_TIMEOUT_CLKS = CLKS_PER_BIT * 100,   // request byte gap timeout, clocks
    parameter ADC_FRONTEND = 0,     // 0: SPI ADC, 1: sigma-delta modulator + CIC
    parameter SPI_CPOL     = 0,            // SPI ADC: sclk idle level
    parameter SPI_CPHA     = 1,            // SPI ADC: 0 sample on the leading, 1 the trailing edge
    parameter SPI_SCLK_DIV = 4,            // SPI ADC: clocks per half sclk period, >= 2
    parameter SD_MCLK_DIV  = 16,           // sigma-delta: clocks per modulator clock, even, >= 4
    parameter CIC_K        = 3,            // sigma-delta: CIC order
    parameter CIC_R        = 1024,         // sigma-delta: decimation ratio, a power of two
    parameter BP_NMAX      = 32,           // BP network: hidden neurons the RAMs hold
    parameter BP_XW        = 18,           // BP network: input width, bits
    parameter BP_WW        = 24,           // BP network: weight width, bits, <= 24
    parameter BP_HF        = 24,           // BP network: fraction bits of h
    parameter BP_FO        = 8,            // BP network: fraction bits of y (ADC LSB)
    parameter BP_OW        = 40            // BP network: output width, bits, 33 .. SW
) (
    input  wire          clk,
    input  wire          rst,
    input  wire          enc_a,
    input  wire          enc_b,
    input  wire          enc_z,
    input  wire          adc_drdy_n,
    input  wire          adc_miso,
    output wire          adc_sclk,
    output wire          adc_cs_n,
    output wire          sd_mclk,
    input  wire          sd_data,
    output wire          step,
    output wire          dir,
    input  wire          uart_rx,
    output wire          uart_tx,
    output wire          led_busy,
    output wire          led_done,
    output wire          led_error
);
    localparam CW   = $clog2(CPR);              // encoder count width, u(CW)
    localparam SW   = DW + NW;                  // window sum S, s(SW)
    localparam QW   = 2 * DW - 1 + NW;          // window sum of squares, u(QW)
    localparam XW   = SW + G + 2 + PW;          // accumulators X, Y, X2, Y2, s(XW)
    localparam MW   = XW + 2;                   // magnitude (the accumulator's CORDIC width)
    localparam U    = SW + G - 2;               // unit exponent of the accumulator's unit sums
    localparam STW  = SW + PW + 2 * XW + 8 * (U + 2 + PW);   // the accumulator's stats bus
    localparam TW   = 33;                       // tag: {static, flags, index}
    localparam TSW  = 48;                       // record time stamp, u(TSW) samples
    localparam FW   = 8;                        // encoder glitch filter length width
    // The tanh table (bp_tanh_rom.v, generated) fixes these formats of the network.
    localparam BP_HI  = 3;                      // table range |h| < 2^HI
    localparam BP_TA  = 9;                      // table index bits
    localparam BP_TF  = 22;                     // fraction bits of tanh
    localparam BP_EF  = 4;                      // extra fraction bits of C1, C2
    localparam BP_C1W = 21;                     // width of C1
    localparam BP_C2W = 14;                     // width of C2
    localparam BP_AW  = (BP_NMAX > 1 ? $clog2(BP_NMAX) : 1) + 2;   // weight address width
    localparam BP_NHW = $clog2(BP_NMAX + 1);    // width of the hidden-neuron count
    localparam RW   = ((SW + BP_FO > NW + BP_OW) ? SW + BP_FO : NW + BP_OW) + 1;   // residual
    localparam LW   = $clog2(FIFO_DEPTH) + 1;   // record FIFO level width
    /* verilator lint_off UNUSEDPARAM */
`include "nsfpga_regmap.vh"
`include "nsfpga_record.vh"
    /* verilator lint_on UNUSEDPARAM */
    // The record FIFO word (record_pack): the payload that travels with the window through
    // count_to_angle and bp_engine, then the engine's residual on top.
    localparam PLW  = REC_OFF_RESIDUAL;         // the payload: the record below the residual
    localparam RECW = REC_BITS;                 // the record FIFO word

    // ---------------------------------------------------------------- encoder
    wire [CW-1:0] enc_count;
    wire          enc_moved;
    wire          enc_illegal;
    wire [15:0]   enc_illegal_count;
    wire          enc_fwd, enc_bwd, enc_index;
    wire          enc_homed, enc_index_err;
    wire [15:0]   enc_index_err_count;
    wire [FW-1:0] cfg_enc_filter;
    wire [CW-1:0] cfg_home_value;
    wire          ctl_home;

    quad_decoder #(.CPR(CPR), .CW(CW), .ICW(16), .FW(FW)) u_quad (
        .clk(clk), .rst(rst),
        .a(enc_a), .b(enc_b), .z(enc_z),
        .cfg_filter(cfg_enc_filter),
        .load(1'b0), .load_value({CW{1'b0}}),
        .home(ctl_home), .home_value(cfg_home_value), .homed(enc_homed),
        .count(enc_count), .moved(enc_moved), .fwd(enc_fwd), .bwd(enc_bwd),
        .illegal(enc_illegal), .illegal_count(enc_illegal_count), .index(enc_index),
        .index_err(enc_index_err), .index_err_count(enc_index_err_count)
    );

    // ---------------------------------------------------------------- gyro ADC
    wire          smp_valid;
    wire [DW-1:0] smp_data;
    wire          smp_sat;
    wire          adc_overrun;
    reg  [DW-1:0] adc_last;
    reg  [15:0]   adc_overruns;

    generate
        if (ADC_FRONTEND == 0) begin : g_spi
            adc_spi #(.DW(DW), .CPOL(SPI_CPOL), .CPHA(SPI_CPHA), .SCLK_DIV(SPI_SCLK_DIV)) u_adc (
                .clk(clk), .rst(rst),
                .drdy_n(adc_drdy_n), .miso(adc_miso), .sclk(adc_sclk), .cs_n(adc_cs_n),
                .m_axis_tvalid(smp_valid), .m_axis_tdata(smp_data), .m_axis_tuser(smp_sat),
                .overrun(adc_overrun)
            );
            assign sd_mclk = 1'b0;
            /* verilator lint_off UNUSEDSIGNAL */
            wire unused_sd = sd_data;
            /* verilator lint_on UNUSEDSIGNAL */
        end else begin : g_sd
            wire sd_bit_valid, sd_bit;

            sd_adc_rx #(.MCLK_DIV(SD_MCLK_DIV)) u_sd (
                .clk(clk), .rst(rst), .sd_mclk(sd_mclk), .sd_data(sd_data),
                .m_axis_tvalid(sd_bit_valid), .m_axis_tdata(sd_bit)
            );

            cic_decimator #(.K(CIC_K), .R(CIC_R), .DW(DW)) u_cic (
                .clk(clk), .rst(rst),
                .s_axis_tvalid(sd_bit_valid), .s_axis_tdata(sd_bit),
                .m_axis_tvalid(smp_valid), .m_axis_tdata(smp_data), .m_axis_tuser(smp_sat)
            );
            assign adc_overrun = 1'b0;
            assign adc_sclk    = 1'b0;
            assign adc_cs_n    = 1'b1;
            /* verilator lint_off UNUSEDSIGNAL */
            wire unused_spi = &{1'b0, adc_drdy_n, adc_miso};
            /* verilator lint_on UNUSEDSIGNAL */
        end
    endgenerate

    always @(posedge clk) begin
        if (rst) begin
            adc_last     <= {DW{1'b0}};
            adc_overruns <= 16'd0;
        end else begin
            if (smp_valid) adc_last <= smp_data;
            if (adc_overrun && adc_overruns != 16'hFFFF) adc_overruns <= adc_overruns + 1'b1;
        end
    end

    // ---------------------------------------------------------------- register file
    wire [7:0]  reg_addr;
    wire        reg_wr, reg_rd, reg_writable;
    wire [31:0] reg_wdata, reg_rdata;

    wire [PW:0]   cfg_npos;
    wire [CW-1:0] cfg_step_int;
    wire [31:0]   cfg_step_frac, cfg_settle, cfg_timeout;
    wire [NW-1:0] cfg_window;
    wire [15:0]   cfg_step_half, cfg_stable;
    wire [WINW:0] cfg_static_windows;
    wire          ctl_start, ctl_record, ctl_abort, ctl_fifo_clear;

    // ---------------------------------------------------------------- sequencer
    wire          seq_busy, seq_done, seq_timeout, seq_aborted;
    wire          integ_start, integ_busy, integ_stop, integ_win_end, integ_win_drop;
    wire [NW-1:0] integ_nsamp;
    wire [WINW:0] integ_nwin;
    wire          seq_recording;
    wire [15:0]   pos_index, pos_flags;
    wire [CW-1:0] pos_count;
    wire          acc_clear, acc_finish;
    wire [CW-1:0] seq_target;
    wire          seq_in_position;

    sequencer #(.CPR(CPR), .CW(CW), .NW(NW), .PW(PW), .WINW(WINW)) u_seq (
        .clk(clk), .rst(rst),
        .start(ctl_start), .record(ctl_record), .abort(ctl_abort),
        .cfg_npos(cfg_npos), .cfg_step_int(cfg_step_int), .cfg_step_frac(cfg_step_frac),
        .cfg_settle(cfg_settle), .cfg_window(cfg_window), .cfg_step_half(cfg_step_half),
        .cfg_stable(cfg_stable), .cfg_timeout(cfg_timeout),
        .cfg_static_windows(cfg_static_windows),
        .enc_count(enc_count), .enc_moved(enc_moved), .enc_illegal(enc_illegal),
        .pos_events({adc_overrun, enc_index_err}),
        .integ_busy(integ_busy), .integ_win_end(integ_win_end),
        .step(step), .dir(dir),
        .integ_start(integ_start), .integ_nsamp(integ_nsamp), .integ_nwin(integ_nwin),
        .integ_stop(integ_stop),
        .pos_index(pos_index), .pos_count(pos_count), .pos_flags(pos_flags),
        .busy(seq_busy), .done(seq_done), .timeout_err(seq_timeout), .aborted(seq_aborted),
        .acc_clear(acc_clear), .acc_finish(acc_finish), .recording(seq_recording),
        .target(seq_target), .in_position(seq_in_position)
    );

    // ---------------------------------------------------------------- window integrator
    wire           win_valid, win_ready;
    wire [NW-1:0]  win_nsamp, win_sat, win_oor;
    wire [SW-1:0]  win_sum;
    wire [QW-1:0]  win_sumsq;
    wire [TW-1:0]  win_tag;
    wire [DW-1:0]  win_min, win_max;
    wire [TSW-1:0] win_tstamp;
    wire [CW-1:0]  win_count, win_spread;
    wire           win_gap;
    wire [DW-1:0]  cfg_adc_limit;

    window_integrator #(.DW(DW), .NW(NW), .TW(TW), .CPR(CPR), .CW(CW), .TSW(TSW),
                        .WINW(WINW)) u_win (
        .clk(clk), .rst(rst),
        .start(integ_start), .n_samples(integ_nsamp), .cfg_nwin(integ_nwin),
        .tag_in({seq_recording, pos_flags, pos_index}), .stop(integ_stop),
        .busy(integ_busy), .win_end(integ_win_end), .win_drop(integ_win_drop),
        .enc_count(enc_count), .cfg_limit(cfg_adc_limit),
        .s_axis_tvalid(smp_valid), .s_axis_tdata(smp_data), .s_axis_tuser(smp_sat),
        .m_axis_tvalid(win_valid), .m_axis_tready(win_ready),
        .m_axis_nsamp(win_nsamp), .m_axis_sum(win_sum), .m_axis_sumsq(win_sumsq),
        .m_axis_tag(win_tag), .m_axis_min(win_min), .m_axis_max(win_max),
        .m_axis_sat(win_sat), .m_axis_oor(win_oor), .m_axis_tstamp(win_tstamp),
        .m_axis_count(win_count), .m_axis_spread(win_spread), .m_axis_gap(win_gap)
    );

    // The record: the window's values (flags: the sequencer's, FLAG_STATIC from the tag and
    // FLAG_DROPPED from the integrator's gap, plus saturated and out-of-range set by
    // record_pack) packed at their offsets; the engine's residual and flags join them at the
    // FIFO (the second path of record_pack, below).
    reg  [15:0]     win_flags;
    always @* begin
        win_flags                       = win_tag[31:16];
        win_flags[REC_BIT_FLAG_STATIC]  = win_tag[32];
        win_flags[REC_BIT_FLAG_DROPPED] = win_gap;
    end
    wire [PLW-1:0]  rec_in;
    wire [PLW-1:0]  bpr_rec;
    wire [RW-1:0]   bpr_residual;
    wire            bpr_res_valid, bpr_sat;
    wire [RECW-1:0] rec_out;

    record_pack #(.CW(CW), .NW(NW), .DW(DW), .SW(SW), .QW(QW), .TSW(TSW), .RW(RW)) u_pack (
        .s_flags(win_flags), .s_index(win_tag[15:0]), .s_encoder(win_count),
        .s_spread(win_spread), .s_nsamp(win_nsamp), .s_sum_y(win_sum), .s_sum_y2(win_sumsq),
        .s_y_min(win_min), .s_y_max(win_max), .s_saturated(win_sat),
        .s_out_of_range(win_oor), .s_tstamp(win_tstamp), .m_payload(rec_in),
        .s_payload(bpr_rec), .s_residual(bpr_residual), .s_res_valid(bpr_res_valid),
        .s_bp_sat(bpr_sat), .m_record(rec_out)
    );

    // ---------------------------------------------------------------- encoder angle
    wire           c2a_in_ready;
    wire           ang_valid, ang_ready;
    wire [31:0]    ang_theta;
    wire [PLW-1:0] ang_rec;
    assign win_ready = c2a_in_ready;

    count_to_angle #(.CPR(CPR), .CW(CW), .TW(PLW)) u_angle (
        .clk(clk), .rst(rst),
        .s_axis_tvalid(win_valid), .s_axis_tready(c2a_in_ready),
        .s_axis_count(win_count), .s_axis_tuser(rec_in),
        .m_axis_tvalid(ang_valid), .m_axis_tready(ang_ready),
        .m_axis_angle(ang_theta), .m_axis_tuser(ang_rec)
    );

    // ---------------------------------------------------------------- BP network
    wire [BP_NHW-1:0] cfg_bp_hidden;
    wire [5:0]        cfg_bp_sh1, cfg_bp_sh2;
    wire [BP_OW-1:0]  cfg_bp_b2;
    wire [4:0]        cfg_bp_grid;
    wire              bp_w_en;
    wire [BP_AW-1:0]  bp_w_addr;
    wire [BP_WW-1:0]  bp_w_data;
    wire              ctl_bp_sweep, ctl_bp_eval;
    wire [31:0]       bp_eval_angle;
    wire              bpr_valid, bpr_ready;
    wire              bpa_valid, bpa_ready;
    wire [31:0]       bpa_theta;
    wire [SW-1:0]     bpa_sum;
    wire              bp_acc_clear, bp_acc_finish, bp_sweep_busy, bp_sweep_done, bp_sweep_sat;
    wire [31:0]       bp_peak_angle;
    wire [BP_OW-1:0]  bp_peak_y, bp_eval_y;
    wire              bp_eval_valid, bp_eval_sat, bp_busy;

    bp_engine #(
        .SW(SW), .NW(NW), .PW(PW), .PLW(PLW), .NMAX(BP_NMAX), .XW(BP_XW), .WW(BP_WW),
        .HF(BP_HF), .HI(BP_HI), .TA(BP_TA), .TF(BP_TF), .EF(BP_EF), .FO(BP_FO), .OW(BP_OW),
        .C1W(BP_C1W), .C2W(BP_C2W), .RW(RW)
    ) u_bp (
        .clk(clk), .rst(rst), .cancel(ctl_start || ctl_abort),
        .cfg_hidden(cfg_bp_hidden), .cfg_sh1(cfg_bp_sh1), .cfg_sh2(cfg_bp_sh2),
        .cfg_b2(cfg_bp_b2), .w_en(bp_w_en), .w_addr(bp_w_addr), .w_data(bp_w_data),
        .cfg_grid(cfg_bp_grid),
        .s_rec_tvalid(ang_valid), .s_rec_tready(ang_ready), .s_rec_angle(ang_theta),
        .s_rec_sum(ang_rec[REC_OFF_SUM_Y +: REC_W_SUM_Y]),
        .s_rec_nsamp(ang_rec[REC_OFF_N +: REC_W_N]),
        .s_rec_payload(ang_rec),
        .m_rec_tvalid(bpr_valid), .m_rec_tready(bpr_ready), .m_rec_payload(bpr_rec),
        .m_rec_residual(bpr_residual), .m_rec_res_valid(bpr_res_valid), .m_rec_sat(bpr_sat),
        .m_acc_tvalid(bpa_valid), .m_acc_tready(bpa_ready), .m_acc_angle(bpa_theta),
        .m_acc_sum(bpa_sum),
        .sweep_start(ctl_bp_sweep && !seq_busy), .acc_clear(bp_acc_clear),
        .acc_finish(bp_acc_finish), .sweep_busy(bp_sweep_busy), .sweep_done(bp_sweep_done),
        .sweep_sat(bp_sweep_sat), .peak_angle(bp_peak_angle), .peak_y(bp_peak_y),
        .eval_start(ctl_bp_eval), .eval_angle(bp_eval_angle), .eval_y(bp_eval_y),
        .eval_valid(bp_eval_valid), .eval_sat(bp_eval_sat), .busy(bp_busy)
    );

    // ---------------------------------------------------------------- record FIFO
    wire            rec_valid, rec_pop;
    wire [RECW-1:0] rec_data;
    wire [LW-1:0]   rec_level;

    fifo_sync #(.W(RECW), .DEPTH(FIFO_DEPTH)) u_fifo (
        .clk(clk), .rst(rst), .clear(ctl_fifo_clear),
        .s_axis_tvalid(bpr_valid), .s_axis_tready(bpr_ready),
        .s_axis_tdata(rec_out),
        .m_axis_tvalid(rec_valid), .m_axis_tready(rec_pop), .m_axis_tdata(rec_data),
        .level(rec_level)
    );

    // ---------------------------------------------------------------- CORDIC accumulation
    wire          acc_busy, acc_heading_valid, acc_overflow;
    wire [XW-1:0] acc_x, acc_y;
    wire [PW:0]   acc_nrec;
    wire [31:0]   acc_heading;
    wire [MW-1:0] acc_magnitude;
    wire [STW-1:0] acc_stats;

    // The sequencer's finish comes once the last record left the integrator; it reaches the
    // accumulator only when every record sent has been accumulated, so none is still on its
    // way through count_to_angle and bp_engine.
    reg [PW:0] nrec_sent;
    reg        finish_pending;
    wire       acc_finish_go = finish_pending && !acc_busy &&
                               ((acc_nrec == nrec_sent) || acc_overflow);

    always @(posedge clk) begin
        if (rst || acc_clear) begin
            nrec_sent       <= {(PW + 1){1'b0}};
            finish_pending <= 1'b0;
        end else begin
            if (win_valid && win_ready) nrec_sent <= nrec_sent + 1'b1;
            if (acc_finish) finish_pending <= 1'b1;
            else if (acc_finish_go) finish_pending <= 1'b0;
        end
    end

    // A static recording's records go to the FIFO only: the engine's copy for the accumulator
    // is taken here and dropped. m_acc carries a record exactly while no sweep runs (the
    // engine starts a sweep only when idle and takes no record during one), and the engine
    // holds that record's payload on m_rec_payload until both copies have left.
    wire bpa_static = !bp_sweep_busy && bpr_rec[REC_OFF_FLAGS + REC_BIT_FLAG_STATIC];
    wire acc_in_ready;
    assign bpa_ready = acc_in_ready || bpa_static;

    seek_accumulator #(.SW(SW), .G(G), .PW(PW), .ITER(ITER), .ZW(ZW), .U(U)) u_acc (
        .clk(clk), .rst(rst),
        .clear(acc_clear || bp_acc_clear), .finish(acc_finish_go || bp_acc_finish),
        .s_axis_tvalid(bpa_valid && !bpa_static), .s_axis_tready(acc_in_ready),
        .s_axis_angle(bpa_theta), .s_axis_sum(bpa_sum),
        .acc_x(acc_x), .acc_y(acc_y), .acc_nrec(acc_nrec),
        .heading(acc_heading), .magnitude(acc_magnitude),
        .heading_valid(acc_heading_valid), .busy(acc_busy), .overflow(acc_overflow),
        .stats(acc_stats)
    );

    // ---------------------------------------------------------------- serial link
    wire       rx_valid, rx_frame_err;
    wire [7:0] rx_data;
    wire       req_valid, req_ready;
    wire [7:0] req_seq, req_cmd, req_status, req_addr, req_count;
    wire [31:0] req_wdata;
    wire       tx_valid, tx_ready;
    wire [7:0] tx_data;

    uart_rx #(.CLKS_PER_BIT(CLKS_PER_BIT)) u_urx (
        .clk(clk), .rst(rst), .rx(uart_rx),
        .m_axis_tvalid(rx_valid), .m_axis_tdata(rx_data), .frame_err(rx_frame_err)
    );

    frame_rx #(.TIMEOUT_CLKS(FRAME_TIMEOUT_CLKS)) u_frx (
        .clk(clk), .rst(rst),
        .s_axis_tvalid(rx_valid), .s_axis_tdata(rx_data),
        .m_axis_tvalid(req_valid), .m_axis_tready(req_ready),
        .m_axis_seq(req_seq), .m_axis_cmd(req_cmd), .m_axis_status(req_status),
        .m_axis_addr(req_addr), .m_axis_count(req_count), .m_axis_wdata(req_wdata)
    );

    reg_bridge #(.NREGS(REGMAP_NREGS)) u_bridge (
        .clk(clk), .rst(rst),
        .s_axis_tvalid(req_valid), .s_axis_tready(req_ready),
        .s_axis_seq(req_seq), .s_axis_cmd(req_cmd), .s_axis_status(req_status),
        .s_axis_addr(req_addr), .s_axis_count(req_count), .s_axis_wdata(req_wdata),
        .m_axis_tvalid(tx_valid), .m_axis_tready(tx_ready), .m_axis_tdata(tx_data),
        .reg_addr(reg_addr), .reg_wr(reg_wr), .reg_wdata(reg_wdata),
        .reg_rd(reg_rd), .reg_rdata(reg_rdata), .reg_writable(reg_writable)
    );

    uart_tx #(.CLKS_PER_BIT(CLKS_PER_BIT)) u_utx (
        .clk(clk), .rst(rst),
        .s_axis_tvalid(tx_valid), .s_axis_tready(tx_ready), .s_axis_tdata(tx_data),
        .tx(uart_tx)
    );

    nsfpga_regs #(
        .CLK_HZ(CLK_HZ), .CPR(CPR), .CW(CW), .DW(DW), .NW(NW), .SW(SW), .QW(QW), .G(G),
        .ITER(ITER), .PW(PW), .WINW(WINW), .XW(XW), .MW(MW), .ADC_FS_UV(ADC_FS_UV), .FW(FW), .TSW(TSW),
        .U(U), .ZW(ZW), .STW(STW),
        .BP_NMAX(BP_NMAX), .BP_XW(BP_XW), .BP_WW(BP_WW), .BP_HF(BP_HF), .BP_HI(BP_HI),
        .BP_TA(BP_TA), .BP_TF(BP_TF), .BP_EF(BP_EF), .BP_FO(BP_FO), .BP_OW(BP_OW), .RW(RW),
        .RECW(RECW), .LW(LW)
    ) u_regs (
        .clk(clk), .rst(rst),
        .reg_addr(reg_addr), .reg_wr(reg_wr), .reg_wdata(reg_wdata),
        .reg_rd(reg_rd), .reg_rdata(reg_rdata), .reg_writable(reg_writable),
        .cfg_npos(cfg_npos), .cfg_step_int(cfg_step_int), .cfg_step_frac(cfg_step_frac),
        .cfg_settle(cfg_settle), .cfg_window(cfg_window), .cfg_step_half(cfg_step_half),
        .cfg_stable(cfg_stable), .cfg_timeout(cfg_timeout),
        .cfg_enc_filter(cfg_enc_filter), .cfg_home_value(cfg_home_value),
        .cfg_adc_limit(cfg_adc_limit), .cfg_static_windows(cfg_static_windows),
        .ctl_home(ctl_home), .ctl_start(ctl_start), .ctl_record(ctl_record), .ctl_abort(ctl_abort), .ctl_fifo_clear(ctl_fifo_clear),
        .seq_busy(seq_busy), .seq_done(seq_done), .seq_timeout(seq_timeout),
        .seq_aborted(seq_aborted), .pos_index(pos_index), .enc_count(enc_count),
        .enc_illegal_count(enc_illegal_count), .enc_homed(enc_homed),
        .enc_index_err_count(enc_index_err_count), .adc_last(adc_last),
        .adc_overruns(adc_overruns),
        .rec_valid(rec_valid), .rec_data(rec_data), .rec_level(rec_level), .rec_pop(rec_pop),
        .acc_busy(acc_busy), .acc_heading_valid(acc_heading_valid), .acc_overflow(acc_overflow),
        .acc_x(acc_x), .acc_y(acc_y), .acc_nrec(acc_nrec),
        .acc_heading(acc_heading), .acc_magnitude(acc_magnitude), .acc_stats(acc_stats),
        .cfg_bp_hidden(cfg_bp_hidden), .cfg_bp_sh1(cfg_bp_sh1), .cfg_bp_sh2(cfg_bp_sh2),
        .cfg_bp_b2(cfg_bp_b2), .cfg_bp_grid(cfg_bp_grid),
        .bp_w_en(bp_w_en), .bp_w_addr(bp_w_addr), .bp_w_data(bp_w_data),
        .ctl_bp_sweep(ctl_bp_sweep), .ctl_bp_eval(ctl_bp_eval), .bp_eval_angle(bp_eval_angle),
        .bp_busy(bp_busy), .bp_done(bp_sweep_done), .bp_eval_valid(bp_eval_valid),
        .bp_sat(bp_sweep_sat || bp_eval_sat), .bp_eval_y(bp_eval_y),
        .bp_peak_angle(bp_peak_angle), .bp_peak_y(bp_peak_y)
    );

    // Outputs of the blocks that this version of the core does not use yet.
    /* verilator lint_off UNUSEDSIGNAL */
    wire unused = &{1'b0, enc_fwd, enc_bwd, enc_index, seq_target, seq_in_position,
                    rx_frame_err, pos_count, integ_win_drop};
    /* verilator lint_on UNUSEDSIGNAL */

    assign led_busy  = seq_busy || acc_busy || bp_busy;
    assign led_done  = seq_done;
    assign led_error = seq_timeout || seq_aborted;

endmodule
`default_nettype wire
