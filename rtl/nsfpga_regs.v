// SPDX-License-Identifier: Apache-2.0
`default_nettype none
// nsfpga_regs: the register file of the core.
//
// Decodes the addresses and fields of rtl/nsfpga_regmap.vh (generated from regmap/nsfpga.rdl)
// on the register bus driven by reg_bridge: a write takes effect at the clock of reg_wr; a read
// returns reg_rdata the clock after reg_rd (registered in 16-address groups, then an 8-way
// multiplexer). reg_writable tells the bridge, combinationally
// from reg_addr, whether a write to that address is allowed.
//
// Holds the seek and static-recording configuration, turns CTRL writes into one-clock
// pulses, shows the head record of the record FIFO as the words REC_0 .. REC_16 (the
// record is packed by record_pack in the layout of rtl/nsfpga_record.vh and unpacked into
// the words by rtl/nsfpga_record_words.vh, both generated from the source) and pops it
// when REC_POP is written with that record's index. Holds the BP network's configuration and turns
// BP_WEIGHT writes into weights-RAM writes (fields ADDR and VALUE). Wide values (sums,
// accumulators) are read as 32-bit words, least significant first, sign- or zero-extended.
module nsfpga_regs #(
    // The core's build parameters (nsfpga_top passes its own; CLK_HZ, CPR, ADC_FS_UV and the
    // formats are also read back through CLK_HZ, CPR, ADC_FS_UV and the CAPS registers).
    parameter CLK_HZ    = 50_000_000,         // core clock, Hz (also the reset of some timings)
    parameter CPR       = 460800,             // encoder counts per revolution
    parameter CW        = $clog2(CPR),        // encoder count width, bits
    parameter DW        = 24,                 // sample width, bits (signed)
    parameter NW        = 20,                 // window length width, bits
    parameter SW        = DW + NW,            // window sum width, bits
    parameter QW        = 2 * DW - 1 + NW,    // window sum of squares width, bits
    parameter G         = 16,                 // accumulator guard bits
    parameter ITER      = 30,                 // CORDIC micro-rotations
    parameter PW        = 12,                 // log2 of the accumulator's record capacity
    parameter WINW      = 20,                 // static recording: up to 2^WINW windows
    parameter XW        = SW + G + 2 + PW,    // accumulator X, Y width, bits (signed)
    parameter MW        = XW + 2,             // magnitude width, bits
    parameter ADC_FS_UV = 10_000_000,         // ADC full scale, microvolts
    parameter FW        = 8,                  // encoder glitch filter length width, bits
    parameter TSW       = 48,                 // record time stamp width, bits
    parameter U         = SW + G - 2,         // accumulator unit exponent
    parameter ZW        = 56,                 // CORDIC internal angle width, bits
    parameter STW       = SW + PW + 2 * XW + 8 * (U + 2 + PW),   // accumulator stats bus width
    parameter BP_NMAX   = 32,                 // BP network: hidden neurons the RAMs hold
    parameter BP_XW     = 18,                 // ... input width, bits
    parameter BP_WW     = 24,                 // ... weight width, bits, <= 24
    parameter BP_HF     = 24,                 // ... fraction bits of h
    parameter BP_HI     = 3,                  // ... tanh table range 2^HI
    parameter BP_TA     = 9,                  // ... tanh table index bits
    parameter BP_TF     = 22,                 // ... fraction bits of tanh
    parameter BP_EF     = 4,                  // ... extra fraction bits of C1, C2
    parameter BP_FO     = 8,                  // ... fraction bits of y
    parameter BP_OW     = 40,                 // ... output width, bits, 33 .. 64
    parameter BP_AW     = (BP_NMAX > 1 ? $clog2(BP_NMAX) : 1) + 2,   // ... weight address width
    parameter BP_NHW    = $clog2(BP_NMAX + 1),                        // ... cfg_bp_hidden width
    parameter RW        = ((SW + BP_FO > NW + BP_OW) ? SW + BP_FO : NW + BP_OW) + 1,  // residual
    parameter RECW      = 32 + 2 * CW + 3 * NW + SW + QW + 2 * DW + TSW + RW,  // = REC_BITS
    parameter LW        = 5                   // record FIFO level width, bits
) (
    input  wire            clk,
    input  wire            rst,
    // register bus (from reg_bridge)
    input  wire [7:0]      reg_addr,
    input  wire            reg_wr,
    input  wire [31:0]     reg_wdata,
    input  wire            reg_rd,
    output reg  [31:0]     reg_rdata,      // combinational from the read registers
    output wire            reg_writable,
    // configuration
    output reg  [PW:0]     cfg_npos,
    output reg  [CW-1:0]   cfg_step_int,
    output reg  [31:0]     cfg_step_frac,
    output reg  [31:0]     cfg_settle,
    output reg  [NW-1:0]   cfg_window,
    output reg  [15:0]     cfg_step_half,
    output reg  [15:0]     cfg_stable,
    output reg  [31:0]     cfg_timeout,
    output reg  [FW-1:0]   cfg_enc_filter,
    output reg  [CW-1:0]   cfg_home_value,
    output reg  [DW-1:0]   cfg_adc_limit,
    output reg  [WINW:0]   cfg_static_windows,
    output reg             ctl_home,
    output reg             ctl_start,
    output reg             ctl_record,
    output reg             ctl_abort,
    output reg             ctl_fifo_clear,
    // status
    input  wire            seq_busy,
    input  wire            seq_done,
    input  wire            seq_timeout,
    input  wire            seq_aborted,
    input  wire [15:0]     pos_index,
    input  wire [CW-1:0]   enc_count,
    input  wire [15:0]     enc_illegal_count,
    input  wire            enc_homed,
    input  wire [15:0]     enc_index_err_count,
    input  wire [DW-1:0]   adc_last,
    input  wire [15:0]     adc_overruns,
    // record FIFO head
    input  wire            rec_valid,
    input  wire [RECW-1:0] rec_data,
    input  wire [LW-1:0]   rec_level,
    output reg             rec_pop,
    // accumulator and on-chip heading
    input  wire            acc_busy,
    input  wire            acc_heading_valid,
    input  wire            acc_overflow,
    input  wire [XW-1:0]   acc_x,
    input  wire [XW-1:0]   acc_y,
    input  wire [PW:0]     acc_nrec,
    input  wire [31:0]     acc_heading,
    input  wire [MW-1:0]   acc_magnitude,
    input  wire [STW-1:0]  acc_stats,
    // BP network
    output reg  [BP_NHW-1:0] cfg_bp_hidden,
    output reg  [5:0]      cfg_bp_sh1,
    output reg  [5:0]      cfg_bp_sh2,
    output reg  [BP_OW-1:0] cfg_bp_b2,
    output reg  [4:0]      cfg_bp_grid,
    output reg             bp_w_en,
    output reg  [BP_AW-1:0] bp_w_addr,
    output reg  [BP_WW-1:0] bp_w_data,
    output reg             ctl_bp_sweep,
    output reg             ctl_bp_eval,
    output reg  [31:0]     bp_eval_angle,
    input  wire            bp_busy,
    input  wire            bp_done,
    input  wire            bp_eval_valid,
    input  wire            bp_sat,
    input  wire [BP_OW-1:0] bp_eval_y,
    input  wire [31:0]     bp_peak_angle,
    input  wire [BP_OW-1:0] bp_peak_y
);
    // The shared map defines every address and bit; not all of them are decoded here.
    /* verilator lint_off UNUSEDPARAM */
`include "nsfpga_regmap.vh"
`include "nsfpga_record.vh"
    /* verilator lint_on UNUSEDPARAM */

    // Reset values (the same as the source's resets) and the read-only format words.
    localparam [31:0] NPOS_RESET = 90;                  // 90 positions
    localparam [31:0] STEP_INT_RESET = CPR / 90;        // CPR / 90 counts, integer part
    localparam [63:0] STEP_FRAC_RESET = ((CPR % 90) * 64'h1_0000_0000) / 90;   // fraction
    localparam [31:0] SETTLE_RESET = CLK_HZ / 2 * 5;  // 2.5 s
    localparam [31:0] STABLE_RESET = CLK_HZ / 1000;   // 1 ms
    localparam [31:0] CAPS =                                               // register CAPS
        (DW << CAPS_DW_LSB) | (SW << CAPS_SW_LSB) | (G << CAPS_G_LSB) | (ITER << CAPS_ITER_LSB);
    localparam [31:0] CAPS2 =                                              // register CAPS2
        (ZW << CAPS2_ZW_LSB) | (PW << CAPS2_PW_LSB) | (U << CAPS2_U_LSB);
    localparam [31:0] BP_CAPS =                                            // register BP_CAPS
        (BP_OW << BP_CAPS_OW_LSB) | (BP_XW << BP_CAPS_XW_LSB) | (BP_WW << BP_CAPS_WW_LSB) |
        (BP_NMAX << BP_CAPS_NMAX_LSB);
    localparam [31:0] BP_CAPS2 =                                           // register BP_CAPS2
        (BP_EF << BP_CAPS2_EF_LSB) | (BP_FO << BP_CAPS2_FO_LSB) | (BP_TF << BP_CAPS2_TF_LSB) |
        (BP_HF << BP_CAPS2_HF_LSB);
    localparam [31:0] BP_CAPS3 =                                           // register BP_CAPS3
        (BP_HI << BP_CAPS3_HI_LSB) | (BP_TA << BP_CAPS3_TA_LSB);

    // The head record: the FIFO word in the generated layout, and its window words
    // rec_words (REC_0 .. REC_16, generated: each value zero- or sign-extended).
    generate
        if (RECW != REC_BITS) begin : g_bad_recw
            nsfpga_regs_recw_must_be_rec_bits_of_nsfpga_record_vh u_bad ();
        end
    endgenerate
`include "nsfpga_record_words.vh"
    wire [REC_W_INDEX-1:0] rec_index = rec_data[REC_OFF_INDEX +: REC_W_INDEX];
    wire [63:0]   bp_out64  = {{(64 - BP_OW){bp_eval_y[BP_OW-1]}}, bp_eval_y};
    wire [63:0]   bp_peak64 = {{(64 - BP_OW){bp_peak_y[BP_OW-1]}}, bp_peak_y};
    wire [63:0]   bp_b2_64  = {{(64 - BP_OW){cfg_bp_b2[BP_OW-1]}}, cfg_bp_b2};
    wire [95:0]   x96       = {{(96 - XW){acc_x[XW-1]}}, acc_x};
    wire [95:0]   y96       = {{(96 - XW){acc_y[XW-1]}}, acc_y};
    wire [95:0]   m96       = {{(96 - MW){1'b0}}, acc_magnitude};

    // The accumulator's exact least-squares sums (seek_accumulator's stats bus: sum S, then
    // X2, Y2, then C1, S1 .. C4, S4), each sign-extended to its words of the STAT_ region.
    localparam SSW = SW + PW;        // width of sum S
    localparam UW  = U + 2 + PW;     // width of each unit sum
    wire [63:0] st_sums = {{(64 - SSW){acc_stats[SSW - 1]}}, acc_stats[SSW-1:0]};
    wire [95:0] st_x2 = {{(96 - XW){acc_stats[SSW + XW - 1]}}, acc_stats[SSW +: XW]};
    wire [95:0] st_y2 = {{(96 - XW){acc_stats[SSW + 2 * XW - 1]}}, acc_stats[SSW + XW +: XW]};
    wire [8*96-1:0] st_units;
    genvar k;
    generate
        for (k = 0; k < 8; k = k + 1) begin : g_unit
            localparam integer OFF = SSW + 2 * XW + k * UW;    // its offset on the bus
            assign st_units[96*k +: 96] = {{(96 - UW){acc_stats[OFF + UW - 1]}},
                                           acc_stats[OFF +: UW]};
        end
    endgenerate
    wire [32*32-1:0] stat_words = {st_units, st_y2, st_x2, st_sums};

    // BP_WEIGHT carries the address in [31:24] and the value in [23:0]; BP_B2_1 the bits above 32.
    generate
        if (BP_WW > BP_WEIGHT_VALUE_WIDTH || BP_AW > BP_WEIGHT_ADDR_WIDTH || BP_OW <= 32 ||
            BP_OW > 64) begin : g_bad_bp
            nsfpga_regs_needs_ww_le_24_aw_le_8_ow_33_to_64 u_bad ();
        end
    endgenerate

    localparam AW = $clog2(REGMAP_NREGS);    // address bits of the map
    wire addr_in_map = (reg_addr >> AW) == 8'd0;
    assign reg_writable = addr_in_map && REGMAP_WRITABLE[reg_addr[AW-1:0]];

    always @(posedge clk) begin
        ctl_start      <= 1'b0;
        ctl_record     <= 1'b0;
        ctl_abort      <= 1'b0;
        ctl_fifo_clear <= 1'b0;
        ctl_home       <= 1'b0;
        rec_pop        <= 1'b0;
        ctl_bp_sweep   <= 1'b0;
        ctl_bp_eval    <= 1'b0;
        bp_w_en        <= 1'b0;
        if (rst) begin
            cfg_npos      <= NPOS_RESET[PW:0];
            cfg_step_int  <= STEP_INT_RESET[CW-1:0];
            cfg_step_frac <= STEP_FRAC_RESET[31:0];
            cfg_settle    <= SETTLE_RESET;
            cfg_window    <= 500;
            cfg_step_half <= 16'd100;
            cfg_stable    <= STABLE_RESET[15:0];
            cfg_timeout   <= CLK_HZ;
            cfg_enc_filter <= {FW{1'b0}};
            cfg_home_value <= {CW{1'b0}};
            cfg_adc_limit  <= {1'b0, {(DW - 1){1'b1}}};
            cfg_static_windows <= {(WINW + 1){1'b0}};
            cfg_bp_hidden  <= {BP_NHW{1'b0}};
            cfg_bp_sh1     <= 6'd0;
            cfg_bp_sh2     <= 6'd0;
            cfg_bp_b2      <= {BP_OW{1'b0}};
            cfg_bp_grid    <= PW[4:0];
            bp_w_addr      <= {BP_AW{1'b0}};
            bp_w_data      <= {BP_WW{1'b0}};
            bp_eval_angle  <= 32'd0;
        end else if (reg_wr) begin
            case (reg_addr)
                REG_CTRL: begin  // write-one pulses
                    ctl_start      <= reg_wdata[BIT_CTRL_START];
                    ctl_abort      <= reg_wdata[BIT_CTRL_ABORT];
                    ctl_fifo_clear <= reg_wdata[BIT_CTRL_FIFO_CLEAR];
                    ctl_home       <= reg_wdata[BIT_CTRL_HOME];
                    ctl_bp_sweep   <= reg_wdata[BIT_CTRL_BP_SWEEP];
                    ctl_record     <= reg_wdata[BIT_CTRL_RECORD];
                end
                REG_NPOS:          cfg_npos      <= reg_wdata[PW:0];
                REG_STEP_INT:      cfg_step_int  <= reg_wdata[CW-1:0];
                REG_STEP_FRAC:     cfg_step_frac <= reg_wdata;
                REG_SETTLE_CLKS:   cfg_settle    <= reg_wdata;
                REG_WINDOW_N:      cfg_window    <= reg_wdata[NW-1:0];
                REG_STEP_HALF:     cfg_step_half <= reg_wdata[15:0];
                REG_STABLE_CLKS:   cfg_stable    <= reg_wdata[15:0];
                REG_INDEX_TIMEOUT: cfg_timeout   <= reg_wdata;
                REG_ENC_FILTER:    cfg_enc_filter <= reg_wdata[FW-1:0];
                REG_ENC_HOME_VALUE: cfg_home_value <= reg_wdata[CW-1:0];
                REG_ADC_LIMIT:     cfg_adc_limit <= reg_wdata[DW-1:0];
                REG_STATIC_WINDOWS: cfg_static_windows <= reg_wdata[WINW:0];
                REG_REC_POP:       rec_pop       <= rec_valid && rec_index ==
                                    reg_wdata[REC_POP_INDEX_LSB +: REC_POP_INDEX_WIDTH];
                REG_BP_HIDDEN:     cfg_bp_hidden <= (reg_wdata > BP_NMAX) ? BP_NMAX[BP_NHW-1:0]
                                                                          : reg_wdata[BP_NHW-1:0];
                REG_BP_SHIFT: begin
                    cfg_bp_sh1 <= reg_wdata[BP_SHIFT_SH1_LSB +: BP_SHIFT_SH1_WIDTH];
                    cfg_bp_sh2 <= reg_wdata[BP_SHIFT_SH2_LSB +: BP_SHIFT_SH2_WIDTH];
                end
                REG_BP_B2_0:       cfg_bp_b2[31:0] <= reg_wdata;
                REG_BP_B2_1:       cfg_bp_b2[BP_OW-1:32] <= reg_wdata[BP_OW-33:0];
                REG_BP_GRID:       cfg_bp_grid   <= (reg_wdata > PW) ? PW[4:0] :
                                                    (reg_wdata == 32'd0) ? 5'd1 : reg_wdata[4:0];
                REG_BP_WEIGHT: begin
                    bp_w_en   <= 1'b1;
                    bp_w_addr <= reg_wdata[BP_WEIGHT_ADDR_LSB +: BP_AW];
                    bp_w_data <= reg_wdata[BP_WEIGHT_VALUE_LSB +: BP_WW];
                end
                REG_BP_EVAL: begin
                    ctl_bp_eval   <= 1'b1;
                    bp_eval_angle <= reg_wdata;
                end
                default: ;
            endcase
        end
    end

    reg [31:0] scratch;
    always @(posedge clk) begin
        if (rst) scratch <= 32'd0;
        else if (reg_wr && reg_addr == REG_SCRATCH) scratch <= reg_wdata;
    end

    reg [31:0] status;
    always @* begin
        status                           = 32'd0;
        status[BIT_STATUS_BUSY]          = seq_busy;
        status[BIT_STATUS_DONE]          = seq_done;
        status[BIT_STATUS_TIMEOUT]       = seq_timeout;
        status[BIT_STATUS_ABORTED]       = seq_aborted;
        status[BIT_STATUS_HEADING_VALID] = acc_heading_valid;
        status[BIT_STATUS_ACC_BUSY]      = acc_busy;
        status[BIT_STATUS_ACC_OVERFLOW]  = acc_overflow;
        status[BIT_STATUS_HOMED]         = enc_homed;
        status[BIT_STATUS_BP_BUSY]       = bp_busy;
        status[BIT_STATUS_BP_DONE]       = bp_done;
        status[BIT_STATUS_BP_EVAL_VALID] = bp_eval_valid;
        status[BIT_STATUS_BP_SAT]        = bp_sat;
    end

    // Read path, two stages so that no clock holds the whole 128-way multiplexer:
    //   words: every register's read value at its address (0 where there is none);
    //   edge after reg_rd: rd_grp[g] = the word at {g, reg_addr[3:0]} for each group g of 16
    //   addresses, and rd_sel = reg_addr[6:4] (rd_zero for addresses >= NREGS);
    //   reg_rdata = rd_grp[rd_sel] (an 8-way multiplexer after the registers), so reg_rdata
    //   is valid the clock after reg_rd as before and holds until the next reg_rd.
    localparam integer NGRP  = REGMAP_NREGS / 16;                     // groups of 16 addresses
    localparam integer STAT0 = {24'd0, REG_STAT_SUM_S_0};              // first STAT_ address
    localparam integer NSTAT = {24'd0, REG_STAT_S4_2} - STAT0 + 1;     // STAT_ words
    localparam integer REC0  = {24'd0, REG_REC_0};                     // first REC_ address
    generate
        if (REGMAP_NREGS != 128) begin : g_bad_nregs
            nsfpga_regs_read_path_needs_128_registers u_bad ();   // rd_sel = reg_addr[6:4]
        end
    endgenerate
    reg [32*REGMAP_NREGS-1:0] words;
    integer si, ri;
    always @* begin
        words = {(32 * REGMAP_NREGS){1'b0}};
        words[32 * REG_ID +: 32] = REGMAP_ID_MAGIC;
        words[32 * REG_VERSION +: 32] = REGMAP_VERSION;
        words[32 * REG_CLK_HZ +: 32] = CLK_HZ;
        words[32 * REG_CPR +: 32] = CPR;
        words[32 * REG_CAPS +: 32] = CAPS;
        words[32 * REG_CAPS2 +: 32] = CAPS2;
        words[32 * REG_ADC_FS_UV +: 32] = ADC_FS_UV;
        words[32 * REG_SCRATCH +: 32] = scratch;
        words[32 * REG_STATUS +: 32] = status;
        words[32 * REG_POS_INDEX +: 32] = {16'd0, pos_index};
        words[32 * REG_ENC_COUNT +: 32] = {{(32 - CW){1'b0}}, enc_count};
        words[32 * REG_ENC_ILLEGAL +: 32] = {16'd0, enc_illegal_count};
        words[32 * REG_ADC_LAST +: 32] = {{(32 - DW){adc_last[DW-1]}}, adc_last};
        words[32 * REG_ENC_INDEX_ERR +: 32] = {16'd0, enc_index_err_count};
        words[32 * REG_ADC_OVERRUNS +: 32] = {16'd0, adc_overruns};
        words[32 * REG_NPOS +: 32] = {{(31 - PW){1'b0}}, cfg_npos};
        words[32 * REG_STEP_INT +: 32] = {{(32 - CW){1'b0}}, cfg_step_int};
        words[32 * REG_STEP_FRAC +: 32] = cfg_step_frac;
        words[32 * REG_SETTLE_CLKS +: 32] = cfg_settle;
        words[32 * REG_WINDOW_N +: 32] = {{(32 - NW){1'b0}}, cfg_window};
        words[32 * REG_STEP_HALF +: 32] = {16'd0, cfg_step_half};
        words[32 * REG_STABLE_CLKS +: 32] = {16'd0, cfg_stable};
        words[32 * REG_INDEX_TIMEOUT +: 32] = cfg_timeout;
        words[32 * REG_ENC_FILTER +: 32] = {{(32 - FW){1'b0}}, cfg_enc_filter};
        words[32 * REG_ENC_HOME_VALUE +: 32] = {{(32 - CW){1'b0}}, cfg_home_value};
        words[32 * REG_ADC_LIMIT +: 32] = {{(32 - DW){1'b0}}, cfg_adc_limit};
        words[32 * REG_STATIC_WINDOWS +: 32] = {{(31 - WINW){1'b0}}, cfg_static_windows};
        words[32 * REG_REC_LEVEL +: 32] = {{(32 - LW){1'b0}}, rec_level};
        for (ri = 0; ri < REC_NWORDS; ri = ri + 1)
            words[32 * (REC0 + ri) +: 32] = rec_words[32 * ri +: 32];
        if (!rec_valid) words[32 * REG_REC_0 +: 32] = 32'd0;
        words[32 * REG_BP_CAPS +: 32] = BP_CAPS;
        words[32 * REG_BP_CAPS2 +: 32] = BP_CAPS2;
        words[32 * REG_BP_CAPS3 +: 32] = BP_CAPS3;
        words[32 * REG_BP_HIDDEN +: 32] = {{(32 - BP_NHW){1'b0}}, cfg_bp_hidden};
        words[32 * REG_BP_SHIFT +: 32] = ({26'd0, cfg_bp_sh2} << BP_SHIFT_SH2_LSB) |
                                         ({26'd0, cfg_bp_sh1} << BP_SHIFT_SH1_LSB);
        words[32 * REG_BP_B2_0 +: 32] = bp_b2_64[31:0];
        words[32 * REG_BP_B2_1 +: 32] = bp_b2_64[63:32];
        words[32 * REG_BP_GRID +: 32] = {27'd0, cfg_bp_grid};
        words[32 * REG_BP_OUT_0 +: 32] = bp_out64[31:0];
        words[32 * REG_BP_OUT_1 +: 32] = bp_out64[63:32];
        words[32 * REG_BP_PEAK_ANGLE +: 32] = bp_peak_angle;
        words[32 * REG_BP_PEAK_0 +: 32] = bp_peak64[31:0];
        words[32 * REG_BP_PEAK_1 +: 32] = bp_peak64[63:32];
        words[32 * REG_ACC_X0 +: 32] = x96[31:0];
        words[32 * REG_ACC_X1 +: 32] = x96[63:32];
        words[32 * REG_ACC_X2 +: 32] = x96[95:64];
        words[32 * REG_ACC_Y0 +: 32] = y96[31:0];
        words[32 * REG_ACC_Y1 +: 32] = y96[63:32];
        words[32 * REG_ACC_Y2 +: 32] = y96[95:64];
        words[32 * REG_ACC_N +: 32] = {{(31 - PW){1'b0}}, acc_nrec};
        words[32 * REG_HEADING +: 32] = acc_heading;
        words[32 * REG_MAG0 +: 32] = m96[31:0];
        words[32 * REG_MAG1 +: 32] = m96[63:32];
        words[32 * REG_MAG2 +: 32] = m96[95:64];
        for (si = 0; si < NSTAT; si = si + 1)
            words[32 * (STAT0 + si) +: 32] = stat_words[32 * si +: 32];
    end

    reg [32*NGRP-1:0] rd_grp;
    reg [2:0]         rd_sel;
    reg               rd_zero;
    integer gi;
    always @(posedge clk) begin
        if (rst) begin
            rd_zero <= 1'b1;
        end else if (reg_rd) begin
            rd_zero <= reg_addr[7];                  // >= REGMAP_NREGS = 128
        end
    end
    always @(posedge clk) begin
        if (reg_rd) begin
            for (gi = 0; gi < NGRP; gi = gi + 1)
                rd_grp[32 * gi +: 32] <= words[32 * (16 * gi + {28'd0, reg_addr[3:0]}) +: 32];
            rd_sel <= reg_addr[6:4];
        end
    end
    always @* reg_rdata = rd_zero ? 32'd0 : rd_grp[32 * rd_sel +: 32];

endmodule
`default_nettype wire
