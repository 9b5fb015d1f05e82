// SPDX-License-Identifier: Apache-2.0
// Register map of the nsfpga core: word addresses, fields, the writable mask.
// Generated from regmap/nsfpga.rdl by tools/regmap.py (`make regmap`); do not edit.
// Addresses are word addresses (the source's byte offsets / 4), as the register bus
// and the serial frames use them. Fields: BIT_<REG>_<FIELD> for a single bit,
// <REG>_<FIELD>_LSB and _WIDTH for the others. Each register's constants follow a
// line with its name, address, access and description.
localparam [31:0] REGMAP_ID_MAGIC = 32'h4E534647;  // the constant of register ID
// the constant of register VERSION, major << 16 | minor
localparam [31:0] REGMAP_VERSION = 32'h00020001;   // VERSION's constant
localparam integer REGMAP_NREGS = 128;  // word addresses the register file decodes, 0 .. NREGS - 1
// ID, 0x00, r: Magic 0x4E534647 ("NSFG")
localparam [7:0] REG_ID = 8'h00;         // word address
localparam integer ID_MAGIC_LSB = 0;     // lowest bit
localparam integer ID_MAGIC_WIDTH = 32;  // width, bits
// VERSION, 0x01, r: Core version, major << 16 | minor
localparam [7:0] REG_VERSION = 8'h01;         // word address
localparam integer VERSION_MINOR_LSB = 0;     // Minor version: lowest bit
localparam integer VERSION_MINOR_WIDTH = 16;  // width, bits
localparam integer VERSION_MAJOR_LSB = 16;    // Major version: lowest bit
localparam integer VERSION_MAJOR_WIDTH = 16;  // width, bits
// CLK_HZ, 0x02, r: Core clock frequency in Hz (build parameter)
localparam [7:0] REG_CLK_HZ = 8'h02;      // word address
localparam integer CLK_HZ_HZ_LSB = 0;     // lowest bit
localparam integer CLK_HZ_HZ_WIDTH = 32;  // width, bits
// CPR, 0x03, r: Encoder counts per revolution (build parameter)
localparam [7:0] REG_CPR = 8'h03;          // word address
localparam integer CPR_COUNTS_LSB = 0;     // lowest bit
localparam integer CPR_COUNTS_WIDTH = 32;  // width, bits
// CAPS, 0x04, r: Datapath formats (build parameters)
localparam [7:0] REG_CAPS = 8'h04;       // word address
localparam integer CAPS_ITER_LSB = 0;    // CORDIC iterations: lowest bit
localparam integer CAPS_ITER_WIDTH = 8;  // width, bits
localparam integer CAPS_G_LSB = 8;       // Guard bits G: lowest bit
localparam integer CAPS_G_WIDTH = 8;     // width, bits
localparam integer CAPS_SW_LSB = 16;     // Window-sum width SW: lowest bit
localparam integer CAPS_SW_WIDTH = 8;    // width, bits
localparam integer CAPS_DW_LSB = 24;     // Sample width DW: lowest bit
localparam integer CAPS_DW_WIDTH = 8;    // width, bits
// ADC_FS_UV, 0x05, r: ADC full scale in microvolts (sample 2^(DW-1) = full scale)
localparam [7:0] REG_ADC_FS_UV = 8'h05;      // word address
localparam integer ADC_FS_UV_UV_LSB = 0;     // lowest bit
localparam integer ADC_FS_UV_UV_WIDTH = 32;  // width, bits
// SCRATCH, 0x06, rw: Free for the host (link test)
localparam [7:0] REG_SCRATCH = 8'h06;        // word address
localparam integer SCRATCH_DATA_LSB = 0;     // lowest bit
localparam integer SCRATCH_DATA_WIDTH = 32;  // width, bits
// CAPS2, 0x07, r: Accumulator formats (build parameters)
localparam [7:0] REG_CAPS2 = 8'h07;     // word address
localparam integer CAPS2_U_LSB = 0;     // Unit exponent U (the unit vector is 2^U): lowest bit
localparam integer CAPS2_U_WIDTH = 8;   // width, bits
// Position bits PW (the accumulator holds 2^PW records): lowest bit
localparam integer CAPS2_PW_LSB = 8;    // lowest bit of PW (above)
localparam integer CAPS2_PW_WIDTH = 8;  // width, bits
localparam integer CAPS2_ZW_LSB = 16;   // CORDIC angle bits ZW: lowest bit
localparam integer CAPS2_ZW_WIDTH = 8;  // width, bits
// CTRL, 0x08, w: Write-one pulses
localparam [7:0] REG_CTRL = 8'h08;           // word address
// Start a seek from the current position (clears the accumulator)
localparam integer BIT_CTRL_START = 0;       // bit of START (above)
localparam integer BIT_CTRL_ABORT = 1;       // Stop the seek
localparam integer BIT_CTRL_FIFO_CLEAR = 2;  // Empty the record FIFO
// Arm homing: the next index sets the count to ENC_HOME_VALUE
localparam integer BIT_CTRL_HOME = 3;        // bit of HOME (above)
// Sweep the network over the grid into the accumulator (ignored during a seek)
localparam integer BIT_CTRL_BP_SWEEP = 4;    // bit of BP_SWEEP (above)
// Start a static recording: STATIC_WINDOWS windows back to back, the turntable held (START wins
//   when both are set)
localparam integer BIT_CTRL_RECORD = 5;      // bit of RECORD (above)
// STATUS, 0x09, r: Sequencer, accumulator and network state
localparam [7:0] REG_STATUS = 8'h09;               // word address
localparam integer BIT_STATUS_BUSY = 0;            // A seek or static recording is running
localparam integer BIT_STATUS_DONE = 1;  // The last seek or recording ended (for any reason)
// The last seek stopped: a position was not reached in time
localparam integer BIT_STATUS_TIMEOUT = 2;         // bit of TIMEOUT (above)
localparam integer BIT_STATUS_ABORTED = 3;         // The last seek or recording was aborted
localparam integer BIT_STATUS_HEADING_VALID = 4;   // HEADING and MAG hold the last seek's result
localparam integer BIT_STATUS_ACC_BUSY = 5;        // The accumulator is working
localparam integer BIT_STATUS_ACC_OVERFLOW = 6;    // More records than the accumulator holds (2^PW)
localparam integer BIT_STATUS_HOMED = 7;  // The encoder count has been set by an index since HOME
localparam integer BIT_STATUS_BP_BUSY = 8;         // The network is evaluating or sweeping
// The last sweep finished: HEADING, MAG, ACC_ and STAT_ describe the network's curve
localparam integer BIT_STATUS_BP_DONE = 9;         // bit of BP_DONE (above)
// BP_OUT holds the output at the last BP_EVAL angle
localparam integer BIT_STATUS_BP_EVAL_VALID = 10;  // bit of BP_EVAL_VALID (above)
localparam integer BIT_STATUS_BP_SAT = 11;  // An output of the last sweep or BP_EVAL saturated
// POS_INDEX, 0x0A, r: Index of the position being measured
localparam [7:0] REG_POS_INDEX = 8'h0A;         // word address
localparam integer POS_INDEX_INDEX_LSB = 0;     // lowest bit
localparam integer POS_INDEX_INDEX_WIDTH = 16;  // width, bits
// ENC_COUNT, 0x0B, r: Live encoder count
localparam [7:0] REG_ENC_COUNT = 8'h0B;         // word address
localparam integer ENC_COUNT_COUNT_LSB = 0;     // lowest bit
localparam integer ENC_COUNT_COUNT_WIDTH = 32;  // width, bits
// ENC_ILLEGAL, 0x0C, r: Illegal encoder transitions since reset (saturating)
localparam [7:0] REG_ENC_ILLEGAL = 8'h0C;         // word address
localparam integer ENC_ILLEGAL_COUNT_LSB = 0;     // lowest bit
localparam integer ENC_ILLEGAL_COUNT_WIDTH = 16;  // width, bits
// ADC_LAST, 0x0D, r: Last ADC sample, sign-extended
localparam [7:0] REG_ADC_LAST = 8'h0D;          // word address
localparam integer ADC_LAST_SAMPLE_LSB = 0;     // lowest bit
localparam integer ADC_LAST_SAMPLE_WIDTH = 32;  // width, bits
// ENC_INDEX_ERR, 0x0E, r: Index checks that found a wrong count, since reset
localparam [7:0] REG_ENC_INDEX_ERR = 8'h0E;         // word address
localparam integer ENC_INDEX_ERR_COUNT_LSB = 0;     // lowest bit
localparam integer ENC_INDEX_ERR_COUNT_WIDTH = 16;  // width, bits
// ADC_OVERRUNS, 0x0F, r: ADC conversions missed (SPI front end), since reset
localparam [7:0] REG_ADC_OVERRUNS = 8'h0F;         // word address
localparam integer ADC_OVERRUNS_COUNT_LSB = 0;     // lowest bit
localparam integer ADC_OVERRUNS_COUNT_WIDTH = 16;  // width, bits
// NPOS, 0x10, rw: Positions per seek, 1 .. 4096
localparam [7:0] REG_NPOS = 8'h10;     // word address
localparam integer NPOS_N_LSB = 0;     // lowest bit
localparam integer NPOS_N_WIDTH = 32;  // width, bits
// STEP_INT, 0x11, rw: Position step in encoder counts, integer part (CPR / n)
localparam [7:0] REG_STEP_INT = 8'h11;          // word address
localparam integer STEP_INT_COUNTS_LSB = 0;     // lowest bit
localparam integer STEP_INT_COUNTS_WIDTH = 32;  // width, bits
// STEP_FRAC, 0x12, rw: Position step, fractional part in 2^-32 counts
localparam [7:0] REG_STEP_FRAC = 8'h12;        // word address
localparam integer STEP_FRAC_FRAC_LSB = 0;     // lowest bit
localparam integer STEP_FRAC_FRAC_WIDTH = 32;  // width, bits
// SETTLE_CLKS, 0x13, rw: Settling time after in-position, clocks
localparam [7:0] REG_SETTLE_CLKS = 8'h13;        // word address
localparam integer SETTLE_CLKS_CLKS_LSB = 0;     // lowest bit
localparam integer SETTLE_CLKS_CLKS_WIDTH = 32;  // width, bits
// WINDOW_N, 0x14, rw: Samples integrated per position
localparam [7:0] REG_WINDOW_N = 8'h14;     // word address
localparam integer WINDOW_N_N_LSB = 0;     // lowest bit
localparam integer WINDOW_N_N_WIDTH = 32;  // width, bits
// STEP_HALF, 0x15, rw: Stepper pulse high and low time, clocks
localparam [7:0] REG_STEP_HALF = 8'h15;        // word address
localparam integer STEP_HALF_CLKS_LSB = 0;     // lowest bit
localparam integer STEP_HALF_CLKS_WIDTH = 16;  // width, bits
// STABLE_CLKS, 0x16, rw: Clocks without encoder change that mean in position
localparam [7:0] REG_STABLE_CLKS = 8'h16;        // word address
localparam integer STABLE_CLKS_CLKS_LSB = 0;     // lowest bit
localparam integer STABLE_CLKS_CLKS_WIDTH = 16;  // width, bits
// INDEX_TIMEOUT, 0x17, rw: Clocks allowed to reach a position, 0 = none
localparam [7:0] REG_INDEX_TIMEOUT = 8'h17;        // word address
localparam integer INDEX_TIMEOUT_CLKS_LSB = 0;     // lowest bit
localparam integer INDEX_TIMEOUT_CLKS_WIDTH = 32;  // width, bits
// ENC_FILTER, 0x18, rw: Encoder glitch filter: A, B, Z must hold a new level this many clocks
localparam [7:0] REG_ENC_FILTER = 8'h18;        // word address
localparam integer ENC_FILTER_CLKS_LSB = 0;     // lowest bit
localparam integer ENC_FILTER_CLKS_WIDTH = 32;  // width, bits
// ENC_HOME_VALUE, 0x19, rw: Count given to the index position by homing
localparam [7:0] REG_ENC_HOME_VALUE = 8'h19;         // word address
localparam integer ENC_HOME_VALUE_COUNT_LSB = 0;     // lowest bit
localparam integer ENC_HOME_VALUE_COUNT_WIDTH = 32;  // width, bits
// ADC_LIMIT, 0x1A, rw: Out-of-range threshold: samples with |y| > ADC_LIMIT are counted
localparam [7:0] REG_ADC_LIMIT = 8'h1A;         // word address
localparam integer ADC_LIMIT_LIMIT_LSB = 0;     // lowest bit
localparam integer ADC_LIMIT_LIMIT_WIDTH = 32;  // width, bits
// STATIC_WINDOWS, 0x1B, rw: Windows of a static recording (CTRL.RECORD), back to back, 1 ..
//   2^WINW; 0 ends it at once
localparam [7:0] REG_STATIC_WINDOWS = 8'h1B;     // word address
localparam integer STATIC_WINDOWS_N_LSB = 0;     // lowest bit
localparam integer STATIC_WINDOWS_N_WIDTH = 32;  // width, bits
// REC_POP, 0x21, w: Write the head record's index to remove it
localparam [7:0] REG_REC_POP = 8'h21;         // word address
localparam integer REC_POP_INDEX_LSB = 0;     // lowest bit
localparam integer REC_POP_INDEX_WIDTH = 16;  // width, bits
// BP_CAPS, 0x22, r: BP network formats (build parameters); 0 = no network
localparam [7:0] REG_BP_CAPS = 8'h22;       // word address
localparam integer BP_CAPS_NMAX_LSB = 0;    // Neurons NMAX: lowest bit
localparam integer BP_CAPS_NMAX_WIDTH = 8;  // width, bits
localparam integer BP_CAPS_WW_LSB = 8;      // Weight width WW: lowest bit
localparam integer BP_CAPS_WW_WIDTH = 8;    // width, bits
localparam integer BP_CAPS_XW_LSB = 16;     // Input width XW: lowest bit
localparam integer BP_CAPS_XW_WIDTH = 8;    // width, bits
localparam integer BP_CAPS_OW_LSB = 24;     // Output width OW: lowest bit
localparam integer BP_CAPS_OW_WIDTH = 8;    // width, bits
// BP_CAPS2, 0x23, r: BP network formats (build parameters)
localparam [7:0] REG_BP_CAPS2 = 8'h23;     // word address
localparam integer BP_CAPS2_HF_LSB = 0;    // Hidden fraction bits HF: lowest bit
localparam integer BP_CAPS2_HF_WIDTH = 8;  // width, bits
localparam integer BP_CAPS2_TF_LSB = 8;    // Tanh fraction bits TF: lowest bit
localparam integer BP_CAPS2_TF_WIDTH = 8;  // width, bits
localparam integer BP_CAPS2_FO_LSB = 16;   // Output fraction bits FO: lowest bit
localparam integer BP_CAPS2_FO_WIDTH = 8;  // width, bits
localparam integer BP_CAPS2_EF_LSB = 24;   // Coefficient extra bits EF: lowest bit
localparam integer BP_CAPS2_EF_WIDTH = 8;  // width, bits
// BP_CAPS3, 0x24, r: BP network formats (build parameters)
localparam [7:0] REG_BP_CAPS3 = 8'h24;     // word address
localparam integer BP_CAPS3_TA_LSB = 0;    // Tanh table index bits TA: lowest bit
localparam integer BP_CAPS3_TA_WIDTH = 8;  // width, bits
localparam integer BP_CAPS3_HI_LSB = 8;    // Table range 2^HI: lowest bit
localparam integer BP_CAPS3_HI_WIDTH = 8;  // width, bits
// BP_HIDDEN, 0x25, rw: Hidden neurons in use, 0 .. NMAX (larger writes give NMAX); 0 = no
//   network (records carry no residual)
localparam [7:0] REG_BP_HIDDEN = 8'h25;     // word address
localparam integer BP_HIDDEN_N_LSB = 0;     // lowest bit
localparam integer BP_HIDDEN_N_WIDTH = 32;  // width, bits
// BP_SHIFT, 0x26, rw: Network shifts
localparam [7:0] REG_BP_SHIFT = 8'h26;      // word address
localparam integer BP_SHIFT_SH1_LSB = 0;    // First-layer shift SH1: lowest bit
localparam integer BP_SHIFT_SH1_WIDTH = 6;  // width, bits
localparam integer BP_SHIFT_SH2_LSB = 8;    // Output shift SH2: lowest bit
localparam integer BP_SHIFT_SH2_WIDTH = 6;  // width, bits
// BP_B2_0, 0x27, rw: Output bias b2 [31:0] (ADC LSB, FO fraction bits)
localparam [7:0] REG_BP_B2_0 = 8'h27;      // word address
localparam integer BP_B2_0_B2_LSB = 0;     // lowest bit
localparam integer BP_B2_0_B2_WIDTH = 32;  // width, bits
// BP_B2_1, 0x28, rw: Output bias b2 [63:32] (bits from OW up are ignored, read sign-extended)
localparam [7:0] REG_BP_B2_1 = 8'h28;      // word address
localparam integer BP_B2_1_B2_LSB = 0;     // lowest bit
localparam integer BP_B2_1_B2_WIDTH = 32;  // width, bits
// BP_WEIGHT, 0x29, w: Write one weights-RAM word
localparam [7:0] REG_BP_WEIGHT = 8'h29;         // word address
localparam integer BP_WEIGHT_VALUE_LSB = 0;     // Value, s(WW): lowest bit
localparam integer BP_WEIGHT_VALUE_WIDTH = 24;  // width, bits
// RAM address 4 j + f (f = 0 w1, 1 b1, 2 w2): lowest bit
localparam integer BP_WEIGHT_ADDR_LSB = 24;     // lowest bit of ADDR (above)
localparam integer BP_WEIGHT_ADDR_WIDTH = 8;    // width, bits
// BP_GRID, 0x2A, rw: Sweep grid: 2^BP_GRID angles, 1 .. PW (0 gives 1, larger gives PW)
localparam [7:0] REG_BP_GRID = 8'h2A;       // word address
localparam integer BP_GRID_LOG2_LSB = 0;    // lowest bit
localparam integer BP_GRID_LOG2_WIDTH = 5;  // width, bits
// BP_EVAL, 0x2B, w: Write an angle (2^32 = 360 deg): evaluate the network there
localparam [7:0] REG_BP_EVAL = 8'h2B;         // word address
localparam integer BP_EVAL_ANGLE_LSB = 0;     // lowest bit
localparam integer BP_EVAL_ANGLE_WIDTH = 32;  // width, bits
// BP_OUT_0, 0x2C, r: Output of the last BP_EVAL [31:0] (ADC LSB, FO fraction bits)
localparam [7:0] REG_BP_OUT_0 = 8'h2C;        // word address
localparam integer BP_OUT_0_WORD_LSB = 0;     // lowest bit
localparam integer BP_OUT_0_WORD_WIDTH = 32;  // width, bits
// BP_OUT_1, 0x2D, r: Output of the last BP_EVAL [63:32] (sign-extended)
localparam [7:0] REG_BP_OUT_1 = 8'h2D;        // word address
localparam integer BP_OUT_1_WORD_LSB = 0;     // lowest bit
localparam integer BP_OUT_1_WORD_WIDTH = 32;  // width, bits
// BP_PEAK_ANGLE, 0x2E, r: Sweep: grid angle of the first largest output
localparam [7:0] REG_BP_PEAK_ANGLE = 8'h2E;        // word address
localparam integer BP_PEAK_ANGLE_WORD_LSB = 0;     // lowest bit
localparam integer BP_PEAK_ANGLE_WORD_WIDTH = 32;  // width, bits
// BP_PEAK_0, 0x2F, r: Sweep: the largest output [31:0]
localparam [7:0] REG_BP_PEAK_0 = 8'h2F;        // word address
localparam integer BP_PEAK_0_WORD_LSB = 0;     // lowest bit
localparam integer BP_PEAK_0_WORD_WIDTH = 32;  // width, bits
// ACC_X0, 0x30, r: Sum X [31:0] (K 2^G sum S cos theta)
localparam [7:0] REG_ACC_X0 = 8'h30;        // word address
localparam integer ACC_X0_WORD_LSB = 0;     // lowest bit
localparam integer ACC_X0_WORD_WIDTH = 32;  // width, bits
// ACC_X1, 0x31, r: Sum X [63:32]
localparam [7:0] REG_ACC_X1 = 8'h31;        // word address
localparam integer ACC_X1_WORD_LSB = 0;     // lowest bit
localparam integer ACC_X1_WORD_WIDTH = 32;  // width, bits
// ACC_X2, 0x32, r: Sum X [95:64] (sign-extended)
localparam [7:0] REG_ACC_X2 = 8'h32;        // word address
localparam integer ACC_X2_WORD_LSB = 0;     // lowest bit
localparam integer ACC_X2_WORD_WIDTH = 32;  // width, bits
// ACC_Y0, 0x33, r: Sum Y [31:0] (K 2^G sum S sin theta)
localparam [7:0] REG_ACC_Y0 = 8'h33;        // word address
localparam integer ACC_Y0_WORD_LSB = 0;     // lowest bit
localparam integer ACC_Y0_WORD_WIDTH = 32;  // width, bits
// ACC_Y1, 0x34, r: Sum Y [63:32]
localparam [7:0] REG_ACC_Y1 = 8'h34;        // word address
localparam integer ACC_Y1_WORD_LSB = 0;     // lowest bit
localparam integer ACC_Y1_WORD_WIDTH = 32;  // width, bits
// ACC_Y2, 0x35, r: Sum Y [95:64] (sign-extended)
localparam [7:0] REG_ACC_Y2 = 8'h35;        // word address
localparam integer ACC_Y2_WORD_LSB = 0;     // lowest bit
localparam integer ACC_Y2_WORD_WIDTH = 32;  // width, bits
// ACC_N, 0x36, r: Records accumulated
localparam [7:0] REG_ACC_N = 8'h36;        // word address
localparam integer ACC_N_WORD_LSB = 0;     // lowest bit
localparam integer ACC_N_WORD_WIDTH = 32;  // width, bits
// HEADING, 0x37, r: On-chip heading atan2(Y, X), 2^32 = 360 deg
localparam [7:0] REG_HEADING = 8'h37;        // word address
localparam integer HEADING_WORD_LSB = 0;     // lowest bit
localparam integer HEADING_WORD_WIDTH = 32;  // width, bits
// MAG0, 0x38, r: K |(X, Y)| [31:0]
localparam [7:0] REG_MAG0 = 8'h38;        // word address
localparam integer MAG0_WORD_LSB = 0;     // lowest bit
localparam integer MAG0_WORD_WIDTH = 32;  // width, bits
// MAG1, 0x39, r: K |(X, Y)| [63:32]
localparam [7:0] REG_MAG1 = 8'h39;        // word address
localparam integer MAG1_WORD_LSB = 0;     // lowest bit
localparam integer MAG1_WORD_WIDTH = 32;  // width, bits
// MAG2, 0x3A, r: K |(X, Y)| [95:64]
localparam [7:0] REG_MAG2 = 8'h3A;        // word address
localparam integer MAG2_WORD_LSB = 0;     // lowest bit
localparam integer MAG2_WORD_WIDTH = 32;  // width, bits
// BP_PEAK_1, 0x3B, r: Sweep: the largest output [63:32] (sign-extended)
localparam [7:0] REG_BP_PEAK_1 = 8'h3B;        // word address
localparam integer BP_PEAK_1_WORD_LSB = 0;     // lowest bit
localparam integer BP_PEAK_1_WORD_WIDTH = 32;  // width, bits
// REC_LEVEL, 0x40, r: Records waiting in the FIFO
localparam [7:0] REG_REC_LEVEL = 8'h40;         // word address
localparam integer REC_LEVEL_LEVEL_LSB = 0;     // lowest bit
localparam integer REC_LEVEL_LEVEL_WIDTH = 32;  // width, bits
// REC_0, 0x41, r: Head record: flags [15:0] and index [31:16] (0 while the FIFO is empty)
localparam [7:0] REG_REC_0 = 8'h41;                  // word address
localparam integer BIT_REC_0_FLAG_MOVED = 0;         // The encoder changed during the window
localparam integer BIT_REC_0_FLAG_ILLEGAL = 1;  // An illegal encoder transition at this position
localparam integer BIT_REC_0_FLAG_INDEX_ERR = 2;     // An index check failed at this position
localparam integer BIT_REC_0_FLAG_OVERRUN = 3;  // An ADC conversion was missed at this position
localparam integer BIT_REC_0_FLAG_SATURATED = 4;     // Saturated samples in the window
localparam integer BIT_REC_0_FLAG_OUT_OF_RANGE = 5;  // Samples beyond ADC_LIMIT in the window
// REC_15/16 hold the residual against the loaded network
localparam integer BIT_REC_0_FLAG_RESIDUAL = 6;      // bit of FLAG_RESIDUAL (above)
localparam integer BIT_REC_0_FLAG_BP_SAT = 7;        // The network's output saturated at this angle
// A window of a static recording (CTRL.RECORD): not accumulated
localparam integer BIT_REC_0_FLAG_STATIC = 8;        // bit of FLAG_STATIC (above)
// Static recording: windows before this one were dropped (the record path was full)
localparam integer BIT_REC_0_FLAG_DROPPED = 9;       // bit of FLAG_DROPPED (above)
localparam integer REC_0_FLAGS_SPARE_LSB = 10;       // Spare flag bits (0 in this core): lowest bit
localparam integer REC_0_FLAGS_SPARE_WIDTH = 6;      // width, bits
// Position index (a static recording: the window number mod 2^16): lowest bit
localparam integer REC_0_INDEX_LSB = 16;             // lowest bit of INDEX (above)
localparam integer REC_0_INDEX_WIDTH = 16;           // width, bits
// REC_1, 0x42, r: Head record: encoder count at the window centre
localparam [7:0] REG_REC_1 = 8'h42;           // word address
localparam integer REC_1_ENCODER_LSB = 0;     // lowest bit
localparam integer REC_1_ENCODER_WIDTH = 32;  // width, bits
// REC_2, 0x43, r: Head record: encoder spread (max - min) over the window
localparam [7:0] REG_REC_2 = 8'h43;          // word address
localparam integer REC_2_SPREAD_LSB = 0;     // lowest bit
localparam integer REC_2_SPREAD_WIDTH = 32;  // width, bits
// REC_3, 0x44, r: Head record: samples N
localparam [7:0] REG_REC_3 = 8'h44;     // word address
localparam integer REC_3_N_LSB = 0;     // lowest bit
localparam integer REC_3_N_WIDTH = 32;  // width, bits
// REC_4, 0x45, r: Head record: sum y [31:0]
localparam [7:0] REG_REC_4 = 8'h45;         // word address
localparam integer REC_4_SUM_Y_LSB = 0;     // lowest bit
localparam integer REC_4_SUM_Y_WIDTH = 32;  // width, bits
// REC_5, 0x46, r: Head record: sum y [63:32] (sign-extended)
localparam [7:0] REG_REC_5 = 8'h46;         // word address
localparam integer REC_5_SUM_Y_LSB = 0;     // lowest bit
localparam integer REC_5_SUM_Y_WIDTH = 32;  // width, bits
// REC_6, 0x47, r: Head record: sum y^2 [31:0]
localparam [7:0] REG_REC_6 = 8'h47;          // word address
localparam integer REC_6_SUM_Y2_LSB = 0;     // lowest bit
localparam integer REC_6_SUM_Y2_WIDTH = 32;  // width, bits
// REC_7, 0x48, r: Head record: sum y^2 [63:32]
localparam [7:0] REG_REC_7 = 8'h48;          // word address
localparam integer REC_7_SUM_Y2_LSB = 0;     // lowest bit
localparam integer REC_7_SUM_Y2_WIDTH = 32;  // width, bits
// REC_8, 0x49, r: Head record: sum y^2 [95:64]
localparam [7:0] REG_REC_8 = 8'h49;          // word address
localparam integer REC_8_SUM_Y2_LSB = 0;     // lowest bit
localparam integer REC_8_SUM_Y2_WIDTH = 32;  // width, bits
// REC_9, 0x4A, r: Head record: smallest sample (sign-extended)
localparam [7:0] REG_REC_9 = 8'h4A;         // word address
localparam integer REC_9_Y_MIN_LSB = 0;     // lowest bit
localparam integer REC_9_Y_MIN_WIDTH = 32;  // width, bits
// REC_10, 0x4B, r: Head record: largest sample (sign-extended)
localparam [7:0] REG_REC_10 = 8'h4B;         // word address
localparam integer REC_10_Y_MAX_LSB = 0;     // lowest bit
localparam integer REC_10_Y_MAX_WIDTH = 32;  // width, bits
// REC_11, 0x4C, r: Head record: saturated samples
localparam [7:0] REG_REC_11 = 8'h4C;             // word address
localparam integer REC_11_SATURATED_LSB = 0;     // lowest bit
localparam integer REC_11_SATURATED_WIDTH = 32;  // width, bits
// REC_12, 0x4D, r: Head record: out-of-range samples (|y| > ADC_LIMIT)
localparam [7:0] REG_REC_12 = 8'h4D;                // word address
localparam integer REC_12_OUT_OF_RANGE_LSB = 0;     // lowest bit
localparam integer REC_12_OUT_OF_RANGE_WIDTH = 32;  // width, bits
// REC_13, 0x4E, r: Head record: time stamp (sample counter at the window's first sample) [31:0]
localparam [7:0] REG_REC_13 = 8'h4E;          // word address
localparam integer REC_13_TSTAMP_LSB = 0;     // lowest bit
localparam integer REC_13_TSTAMP_WIDTH = 32;  // width, bits
// REC_14, 0x4F, r: Head record: time stamp [63:32]
localparam [7:0] REG_REC_14 = 8'h4F;          // word address
localparam integer REC_14_TSTAMP_LSB = 0;     // lowest bit
localparam integer REC_14_TSTAMP_WIDTH = 32;  // width, bits
// REC_15, 0x50, r: Head record: residual sum S 2^FO - N y(theta) against the network [31:0]
localparam [7:0] REG_REC_15 = 8'h50;            // word address
localparam integer REC_15_RESIDUAL_LSB = 0;     // lowest bit
localparam integer REC_15_RESIDUAL_WIDTH = 32;  // width, bits
// REC_16, 0x51, r: Head record: residual sum [63:32] (sign-extended)
localparam [7:0] REG_REC_16 = 8'h51;            // word address
localparam integer REC_16_RESIDUAL_LSB = 0;     // lowest bit
localparam integer REC_16_RESIDUAL_WIDTH = 32;  // width, bits
// STAT_SUM_S_0, 0x52, r: sum S, bits [31:0]
localparam [7:0] REG_STAT_SUM_S_0 = 8'h52;       // word address
localparam integer STAT_SUM_S_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_SUM_S_0_SUM_WIDTH = 32;  // width, bits
// STAT_SUM_S_1, 0x53, r: sum S, bits [63:32]
localparam [7:0] REG_STAT_SUM_S_1 = 8'h53;       // word address
localparam integer STAT_SUM_S_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_SUM_S_1_SUM_WIDTH = 32;  // width, bits
// STAT_X2_0, 0x54, r: K 2^G sum S cos 2 theta, bits [31:0]
localparam [7:0] REG_STAT_X2_0 = 8'h54;       // word address
localparam integer STAT_X2_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_X2_0_SUM_WIDTH = 32;  // width, bits
// STAT_X2_1, 0x55, r: K 2^G sum S cos 2 theta, bits [63:32]
localparam [7:0] REG_STAT_X2_1 = 8'h55;       // word address
localparam integer STAT_X2_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_X2_1_SUM_WIDTH = 32;  // width, bits
// STAT_X2_2, 0x56, r: K 2^G sum S cos 2 theta, bits [95:64]
localparam [7:0] REG_STAT_X2_2 = 8'h56;       // word address
localparam integer STAT_X2_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_X2_2_SUM_WIDTH = 32;  // width, bits
// STAT_Y2_0, 0x57, r: K 2^G sum S sin 2 theta, bits [31:0]
localparam [7:0] REG_STAT_Y2_0 = 8'h57;       // word address
localparam integer STAT_Y2_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_Y2_0_SUM_WIDTH = 32;  // width, bits
// STAT_Y2_1, 0x58, r: K 2^G sum S sin 2 theta, bits [63:32]
localparam [7:0] REG_STAT_Y2_1 = 8'h58;       // word address
localparam integer STAT_Y2_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_Y2_1_SUM_WIDTH = 32;  // width, bits
// STAT_Y2_2, 0x59, r: K 2^G sum S sin 2 theta, bits [95:64]
localparam [7:0] REG_STAT_Y2_2 = 8'h59;       // word address
localparam integer STAT_Y2_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_Y2_2_SUM_WIDTH = 32;  // width, bits
// STAT_C1_0, 0x5A, r: K 2^U sum cos 1 theta, bits [31:0]
localparam [7:0] REG_STAT_C1_0 = 8'h5A;       // word address
localparam integer STAT_C1_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C1_0_SUM_WIDTH = 32;  // width, bits
// STAT_C1_1, 0x5B, r: K 2^U sum cos 1 theta, bits [63:32]
localparam [7:0] REG_STAT_C1_1 = 8'h5B;       // word address
localparam integer STAT_C1_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C1_1_SUM_WIDTH = 32;  // width, bits
// STAT_C1_2, 0x5C, r: K 2^U sum cos 1 theta, bits [95:64]
localparam [7:0] REG_STAT_C1_2 = 8'h5C;       // word address
localparam integer STAT_C1_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C1_2_SUM_WIDTH = 32;  // width, bits
// STAT_S1_0, 0x5D, r: K 2^U sum sin 1 theta, bits [31:0]
localparam [7:0] REG_STAT_S1_0 = 8'h5D;       // word address
localparam integer STAT_S1_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S1_0_SUM_WIDTH = 32;  // width, bits
// STAT_S1_1, 0x5E, r: K 2^U sum sin 1 theta, bits [63:32]
localparam [7:0] REG_STAT_S1_1 = 8'h5E;       // word address
localparam integer STAT_S1_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S1_1_SUM_WIDTH = 32;  // width, bits
// STAT_S1_2, 0x5F, r: K 2^U sum sin 1 theta, bits [95:64]
localparam [7:0] REG_STAT_S1_2 = 8'h5F;       // word address
localparam integer STAT_S1_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S1_2_SUM_WIDTH = 32;  // width, bits
// STAT_C2_0, 0x60, r: K 2^U sum cos 2 theta, bits [31:0]
localparam [7:0] REG_STAT_C2_0 = 8'h60;       // word address
localparam integer STAT_C2_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C2_0_SUM_WIDTH = 32;  // width, bits
// STAT_C2_1, 0x61, r: K 2^U sum cos 2 theta, bits [63:32]
localparam [7:0] REG_STAT_C2_1 = 8'h61;       // word address
localparam integer STAT_C2_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C2_1_SUM_WIDTH = 32;  // width, bits
// STAT_C2_2, 0x62, r: K 2^U sum cos 2 theta, bits [95:64]
localparam [7:0] REG_STAT_C2_2 = 8'h62;       // word address
localparam integer STAT_C2_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C2_2_SUM_WIDTH = 32;  // width, bits
// STAT_S2_0, 0x63, r: K 2^U sum sin 2 theta, bits [31:0]
localparam [7:0] REG_STAT_S2_0 = 8'h63;       // word address
localparam integer STAT_S2_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S2_0_SUM_WIDTH = 32;  // width, bits
// STAT_S2_1, 0x64, r: K 2^U sum sin 2 theta, bits [63:32]
localparam [7:0] REG_STAT_S2_1 = 8'h64;       // word address
localparam integer STAT_S2_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S2_1_SUM_WIDTH = 32;  // width, bits
// STAT_S2_2, 0x65, r: K 2^U sum sin 2 theta, bits [95:64]
localparam [7:0] REG_STAT_S2_2 = 8'h65;       // word address
localparam integer STAT_S2_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S2_2_SUM_WIDTH = 32;  // width, bits
// STAT_C3_0, 0x66, r: K 2^U sum cos 3 theta, bits [31:0]
localparam [7:0] REG_STAT_C3_0 = 8'h66;       // word address
localparam integer STAT_C3_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C3_0_SUM_WIDTH = 32;  // width, bits
// STAT_C3_1, 0x67, r: K 2^U sum cos 3 theta, bits [63:32]
localparam [7:0] REG_STAT_C3_1 = 8'h67;       // word address
localparam integer STAT_C3_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C3_1_SUM_WIDTH = 32;  // width, bits
// STAT_C3_2, 0x68, r: K 2^U sum cos 3 theta, bits [95:64]
localparam [7:0] REG_STAT_C3_2 = 8'h68;       // word address
localparam integer STAT_C3_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C3_2_SUM_WIDTH = 32;  // width, bits
// STAT_S3_0, 0x69, r: K 2^U sum sin 3 theta, bits [31:0]
localparam [7:0] REG_STAT_S3_0 = 8'h69;       // word address
localparam integer STAT_S3_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S3_0_SUM_WIDTH = 32;  // width, bits
// STAT_S3_1, 0x6A, r: K 2^U sum sin 3 theta, bits [63:32]
localparam [7:0] REG_STAT_S3_1 = 8'h6A;       // word address
localparam integer STAT_S3_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S3_1_SUM_WIDTH = 32;  // width, bits
// STAT_S3_2, 0x6B, r: K 2^U sum sin 3 theta, bits [95:64]
localparam [7:0] REG_STAT_S3_2 = 8'h6B;       // word address
localparam integer STAT_S3_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S3_2_SUM_WIDTH = 32;  // width, bits
// STAT_C4_0, 0x6C, r: K 2^U sum cos 4 theta, bits [31:0]
localparam [7:0] REG_STAT_C4_0 = 8'h6C;       // word address
localparam integer STAT_C4_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C4_0_SUM_WIDTH = 32;  // width, bits
// STAT_C4_1, 0x6D, r: K 2^U sum cos 4 theta, bits [63:32]
localparam [7:0] REG_STAT_C4_1 = 8'h6D;       // word address
localparam integer STAT_C4_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C4_1_SUM_WIDTH = 32;  // width, bits
// STAT_C4_2, 0x6E, r: K 2^U sum cos 4 theta, bits [95:64]
localparam [7:0] REG_STAT_C4_2 = 8'h6E;       // word address
localparam integer STAT_C4_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_C4_2_SUM_WIDTH = 32;  // width, bits
// STAT_S4_0, 0x6F, r: K 2^U sum sin 4 theta, bits [31:0]
localparam [7:0] REG_STAT_S4_0 = 8'h6F;       // word address
localparam integer STAT_S4_0_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S4_0_SUM_WIDTH = 32;  // width, bits
// STAT_S4_1, 0x70, r: K 2^U sum sin 4 theta, bits [63:32]
localparam [7:0] REG_STAT_S4_1 = 8'h70;       // word address
localparam integer STAT_S4_1_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S4_1_SUM_WIDTH = 32;  // width, bits
// STAT_S4_2, 0x71, r: K 2^U sum sin 4 theta, bits [95:64]
localparam [7:0] REG_STAT_S4_2 = 8'h71;       // word address
localparam integer STAT_S4_2_SUM_LSB = 0;     // lowest bit
localparam integer STAT_S4_2_SUM_WIDTH = 32;  // width, bits
localparam [127:0] REGMAP_WRITABLE =  // bit a: word address a is writable
    128'h000000000000000000000FE20FFF0140;
