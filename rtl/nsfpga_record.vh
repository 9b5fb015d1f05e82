// SPDX-License-Identifier: Apache-2.0
// The record FIFO word: every record value at its offset, from the LSB up, in the
// order of the record window (REC_0 upwards). rtl/record_pack.v packs it,
// rtl/nsfpga_record_words.vh unpacks it into the REC_ words.
// Generated from regmap/nsfpga.rdl by tools/regmap.py (`make regmap`); do not edit.
// Needs the parameters CW, NW, SW, QW, DW, TSW, RW in scope where it is included.
// REC_OFF_<VALUE>: its lowest bit in the word; REC_W_<VALUE>: its width, bits.
localparam integer REC_OFF_FLAGS = 0;  // flags: The fields FLAG_MOVED .. FLAGS_SPARE of REC_0
localparam integer REC_W_FLAGS = 16;                    // flags, unsigned
// index: Position index (a static recording: the window number mod 2^16)
localparam integer REC_OFF_INDEX = REC_OFF_FLAGS + REC_W_FLAGS;  // index (above)
localparam integer REC_W_INDEX = 16;                    // index, unsigned
// encoder: Head record: encoder count at the window centre
localparam integer REC_OFF_ENCODER = REC_OFF_INDEX + REC_W_INDEX;  // encoder (above)
localparam integer REC_W_ENCODER = CW;  // encoder, unsigned (the words carry 32 bits)
// spread: Head record: encoder spread (max - min) over the window
localparam integer REC_OFF_SPREAD = REC_OFF_ENCODER + REC_W_ENCODER;  // spread (above)
localparam integer REC_W_SPREAD = CW;  // spread, unsigned (the words carry 32 bits)
localparam integer REC_OFF_N = REC_OFF_SPREAD + REC_W_SPREAD;  // n: Head record: samples N
localparam integer REC_W_N = NW;                        // n, unsigned (the words carry 32 bits)
localparam integer REC_OFF_SUM_Y = REC_OFF_N + REC_W_N;  // sum_y: Head record: sum y
localparam integer REC_W_SUM_Y = SW;                    // sum_y, signed (the words carry 64 bits)
localparam integer REC_OFF_SUM_Y2 = REC_OFF_SUM_Y + REC_W_SUM_Y;  // sum_y2: Head record: sum y^2
localparam integer REC_W_SUM_Y2 = QW;  // sum_y2, unsigned (the words carry 96 bits)
// y_min: Head record: smallest sample (sign-extended)
localparam integer REC_OFF_Y_MIN = REC_OFF_SUM_Y2 + REC_W_SUM_Y2;  // y_min (above)
localparam integer REC_W_Y_MIN = DW;                    // y_min, signed (the words carry 32 bits)
// y_max: Head record: largest sample (sign-extended)
localparam integer REC_OFF_Y_MAX = REC_OFF_Y_MIN + REC_W_Y_MIN;  // y_max (above)
localparam integer REC_W_Y_MAX = DW;                    // y_max, signed (the words carry 32 bits)
// saturated: Head record: saturated samples
localparam integer REC_OFF_SATURATED = REC_OFF_Y_MAX + REC_W_Y_MAX;  // saturated (above)
localparam integer REC_W_SATURATED = NW;  // saturated, unsigned (the words carry 32 bits)
// out_of_range: Head record: out-of-range samples (|y| > ADC_LIMIT)
localparam integer REC_OFF_OUT_OF_RANGE = REC_OFF_SATURATED + REC_W_SATURATED;  // (above)
localparam integer REC_W_OUT_OF_RANGE = NW;  // out_of_range, unsigned (the words carry 32 bits)
// tstamp: Head record: time stamp (sample counter at the window's first sample)
localparam integer REC_OFF_TSTAMP = REC_OFF_OUT_OF_RANGE + REC_W_OUT_OF_RANGE;  // tstamp (above)
localparam integer REC_W_TSTAMP = TSW;  // tstamp, unsigned (the words carry 64 bits)
// residual: Head record: residual sum S 2^FO - N y(theta) against the network
localparam integer REC_OFF_RESIDUAL = REC_OFF_TSTAMP + REC_W_TSTAMP;  // residual (above)
localparam integer REC_W_RESIDUAL = RW;  // residual, signed (the words carry 64 bits)
// width of the record FIFO word, bits
localparam integer REC_BITS = REC_OFF_RESIDUAL + REC_W_RESIDUAL;  // record word width
localparam integer REC_NWORDS = 17;  // words of the record window, REC_0 .. REC_16
// bit fields of the record values: their bit in the value
localparam integer REC_BIT_FLAG_MOVED = 0;         // The encoder changed during the window
localparam integer REC_BIT_FLAG_ILLEGAL = 1;       // An illegal encoder transition at this position
localparam integer REC_BIT_FLAG_INDEX_ERR = 2;     // An index check failed at this position
localparam integer REC_BIT_FLAG_OVERRUN = 3;       // An ADC conversion was missed at this position
localparam integer REC_BIT_FLAG_SATURATED = 4;     // Saturated samples in the window
localparam integer REC_BIT_FLAG_OUT_OF_RANGE = 5;  // Samples beyond ADC_LIMIT in the window
// REC_15/16 hold the residual against the loaded network
localparam integer REC_BIT_FLAG_RESIDUAL = 6;      // bit of FLAG_RESIDUAL (above)
localparam integer REC_BIT_FLAG_BP_SAT = 7;        // The network's output saturated at this angle
// A window of a static recording (CTRL.RECORD): not accumulated
localparam integer REC_BIT_FLAG_STATIC = 8;        // bit of FLAG_STATIC (above)
// Static recording: windows before this one were dropped (the record path was full)
localparam integer REC_BIT_FLAG_DROPPED = 9;       // bit of FLAG_DROPPED (above)
