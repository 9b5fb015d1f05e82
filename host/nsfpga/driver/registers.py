# SPDX-License-Identifier: Apache-2.0
"""The nsfpga register map as plain data, generated from regmap/nsfpga.rdl.

Do not edit: change the source and run `make regmap` (tools/regmap.py). Addresses are
word addresses.
Every field has its bit position (lsb, width), access (r, rw, w), sign and reset (a
constant, or reset_expr, an expression of the build parameters); a Value is a logical
value spread over several fields or words, least significant first (group.name).
nsfpga.driver.regfields decodes and encodes words with these tables.
"""
# ruff: noqa: E501

from __future__ import annotations

from typing import NamedTuple


class Field(NamedTuple):
    name: str
    lsb: int
    width: int
    access: str
    signed: bool
    value: str | None
    reset: int | None
    reset_expr: str | None
    rtl_width: str | None
    doc: str


class Register(NamedTuple):
    name: str
    addr: int
    access: str
    doc: str
    fields: tuple[Field, ...]


class Value(NamedTuple):
    name: str
    signed: bool
    width: int
    parts: tuple[tuple[str, str], ...]
    rtl_width: str | None
    doc: str


ID_MAGIC = 0x4E534647
VERSION = 0x00020001
NREGS = 128
RECORD_WORDS = 17

REG_ID = 0x00
REG_VERSION = 0x01
REG_CLK_HZ = 0x02
REG_CPR = 0x03
REG_CAPS = 0x04
REG_ADC_FS_UV = 0x05
REG_SCRATCH = 0x06
REG_CAPS2 = 0x07
REG_CTRL = 0x08
REG_STATUS = 0x09
REG_POS_INDEX = 0x0A
REG_ENC_COUNT = 0x0B
REG_ENC_ILLEGAL = 0x0C
REG_ADC_LAST = 0x0D
REG_ENC_INDEX_ERR = 0x0E
REG_ADC_OVERRUNS = 0x0F
REG_NPOS = 0x10
REG_STEP_INT = 0x11
REG_STEP_FRAC = 0x12
REG_SETTLE_CLKS = 0x13
REG_WINDOW_N = 0x14
REG_STEP_HALF = 0x15
REG_STABLE_CLKS = 0x16
REG_INDEX_TIMEOUT = 0x17
REG_ENC_FILTER = 0x18
REG_ENC_HOME_VALUE = 0x19
REG_ADC_LIMIT = 0x1A
REG_STATIC_WINDOWS = 0x1B
REG_REC_POP = 0x21
REG_BP_CAPS = 0x22
REG_BP_CAPS2 = 0x23
REG_BP_CAPS3 = 0x24
REG_BP_HIDDEN = 0x25
REG_BP_SHIFT = 0x26
REG_BP_B2_0 = 0x27
REG_BP_B2_1 = 0x28
REG_BP_WEIGHT = 0x29
REG_BP_GRID = 0x2A
REG_BP_EVAL = 0x2B
REG_BP_OUT_0 = 0x2C
REG_BP_OUT_1 = 0x2D
REG_BP_PEAK_ANGLE = 0x2E
REG_BP_PEAK_0 = 0x2F
REG_ACC_X0 = 0x30
REG_ACC_X1 = 0x31
REG_ACC_X2 = 0x32
REG_ACC_Y0 = 0x33
REG_ACC_Y1 = 0x34
REG_ACC_Y2 = 0x35
REG_ACC_N = 0x36
REG_HEADING = 0x37
REG_MAG0 = 0x38
REG_MAG1 = 0x39
REG_MAG2 = 0x3A
REG_BP_PEAK_1 = 0x3B
REG_REC_LEVEL = 0x40
REG_REC_0 = 0x41
REG_REC_1 = 0x42
REG_REC_2 = 0x43
REG_REC_3 = 0x44
REG_REC_4 = 0x45
REG_REC_5 = 0x46
REG_REC_6 = 0x47
REG_REC_7 = 0x48
REG_REC_8 = 0x49
REG_REC_9 = 0x4A
REG_REC_10 = 0x4B
REG_REC_11 = 0x4C
REG_REC_12 = 0x4D
REG_REC_13 = 0x4E
REG_REC_14 = 0x4F
REG_REC_15 = 0x50
REG_REC_16 = 0x51
REG_STAT_SUM_S_0 = 0x52
REG_STAT_SUM_S_1 = 0x53
REG_STAT_X2_0 = 0x54
REG_STAT_X2_1 = 0x55
REG_STAT_X2_2 = 0x56
REG_STAT_Y2_0 = 0x57
REG_STAT_Y2_1 = 0x58
REG_STAT_Y2_2 = 0x59
REG_STAT_C1_0 = 0x5A
REG_STAT_C1_1 = 0x5B
REG_STAT_C1_2 = 0x5C
REG_STAT_S1_0 = 0x5D
REG_STAT_S1_1 = 0x5E
REG_STAT_S1_2 = 0x5F
REG_STAT_C2_0 = 0x60
REG_STAT_C2_1 = 0x61
REG_STAT_C2_2 = 0x62
REG_STAT_S2_0 = 0x63
REG_STAT_S2_1 = 0x64
REG_STAT_S2_2 = 0x65
REG_STAT_C3_0 = 0x66
REG_STAT_C3_1 = 0x67
REG_STAT_C3_2 = 0x68
REG_STAT_S3_0 = 0x69
REG_STAT_S3_1 = 0x6A
REG_STAT_S3_2 = 0x6B
REG_STAT_C4_0 = 0x6C
REG_STAT_C4_1 = 0x6D
REG_STAT_C4_2 = 0x6E
REG_STAT_S4_0 = 0x6F
REG_STAT_S4_1 = 0x70
REG_STAT_S4_2 = 0x71

REGISTERS: tuple[Register, ...] = (
    Register('ID', 0x00, 'r', 'Magic 0x4E534647 ("NSFG")', (
        Field('MAGIC', 0, 32, 'r', False, 'info.id', 0x4E534647, None, None, ''),
    )),
    Register('VERSION', 0x01, 'r', 'Core version, major << 16 | minor', (
        Field('MINOR', 0, 16, 'r', False, 'info.version', 0x1, None, None, 'Minor version'),
        Field('MAJOR', 16, 16, 'r', False, 'info.version', 0x2, None, None, 'Major version'),
    )),
    Register('CLK_HZ', 0x02, 'r', 'Core clock frequency in Hz (build parameter)', (
        Field('HZ', 0, 32, 'r', False, 'info.clk_hz', None, 'CLK_HZ', None, ''),
    )),
    Register('CPR', 0x03, 'r', 'Encoder counts per revolution (build parameter)', (
        Field('COUNTS', 0, 32, 'r', False, 'info.cpr', None, 'CPR', None, ''),
    )),
    Register('CAPS', 0x04, 'r', 'Datapath formats (build parameters)', (
        Field('ITER', 0, 8, 'r', False, 'info.iterations', None, 'ITER', None, 'CORDIC iterations'),
        Field('G', 8, 8, 'r', False, 'info.guard_bits', None, 'G', None, 'Guard bits G'),
        Field('SW', 16, 8, 'r', False, 'info.sum_width', None, 'SW', None, 'Window-sum width SW'),
        Field('DW', 24, 8, 'r', False, 'info.sample_width', None, 'DW', None, 'Sample width DW'),
    )),
    Register('ADC_FS_UV', 0x05, 'r', 'ADC full scale in microvolts (sample 2^(DW-1) = full scale)', (
        Field('UV', 0, 32, 'r', False, 'info.adc_fs_uv', None, 'ADC_FS_UV', None, ''),
    )),
    Register('SCRATCH', 0x06, 'rw', 'Free for the host (link test)', (
        Field('DATA', 0, 32, 'rw', False, None, 0x0, None, None, ''),
    )),
    Register('CAPS2', 0x07, 'r', 'Accumulator formats (build parameters)', (
        Field('U', 0, 8, 'r', False, 'info.unit_exp', None, 'U', None, 'Unit exponent U (the unit vector is 2^U)'),
        Field('PW', 8, 8, 'r', False, 'info.position_bits', None, 'PW', None, 'Position bits PW (the accumulator holds 2^PW records)'),
        Field('ZW', 16, 8, 'r', False, 'info.angle_bits', None, 'ZW', None, 'CORDIC angle bits ZW'),
    )),
    Register('CTRL', 0x08, 'w', 'Write-one pulses', (
        Field('START', 0, 1, 'w', False, None, 0x0, None, None, 'Start a seek from the current position (clears the accumulator)'),
        Field('ABORT', 1, 1, 'w', False, None, 0x0, None, None, 'Stop the seek'),
        Field('FIFO_CLEAR', 2, 1, 'w', False, None, 0x0, None, None, 'Empty the record FIFO'),
        Field('HOME', 3, 1, 'w', False, None, 0x0, None, None, 'Arm homing: the next index sets the count to ENC_HOME_VALUE'),
        Field('BP_SWEEP', 4, 1, 'w', False, None, 0x0, None, None, 'Sweep the network over the grid into the accumulator (ignored during a seek)'),
        Field('RECORD', 5, 1, 'w', False, None, 0x0, None, None, 'Start a static recording: STATIC_WINDOWS windows back to back, the turntable held (START wins when both are set)'),
    )),
    Register('STATUS', 0x09, 'r', 'Sequencer, accumulator and network state', (
        Field('BUSY', 0, 1, 'r', False, None, None, None, None, 'A seek or static recording is running'),
        Field('DONE', 1, 1, 'r', False, None, None, None, None, 'The last seek or recording ended (for any reason)'),
        Field('TIMEOUT', 2, 1, 'r', False, None, None, None, None, 'The last seek stopped: a position was not reached in time'),
        Field('ABORTED', 3, 1, 'r', False, None, None, None, None, 'The last seek or recording was aborted'),
        Field('HEADING_VALID', 4, 1, 'r', False, None, None, None, None, "HEADING and MAG hold the last seek's result"),
        Field('ACC_BUSY', 5, 1, 'r', False, None, None, None, None, 'The accumulator is working'),
        Field('ACC_OVERFLOW', 6, 1, 'r', False, None, None, None, None, 'More records than the accumulator holds (2^PW)'),
        Field('HOMED', 7, 1, 'r', False, None, None, None, None, 'The encoder count has been set by an index since HOME'),
        Field('BP_BUSY', 8, 1, 'r', False, None, None, None, None, 'The network is evaluating or sweeping'),
        Field('BP_DONE', 9, 1, 'r', False, None, None, None, None, "The last sweep finished: HEADING, MAG, ACC_ and STAT_ describe the network's curve"),
        Field('BP_EVAL_VALID', 10, 1, 'r', False, None, None, None, None, 'BP_OUT holds the output at the last BP_EVAL angle'),
        Field('BP_SAT', 11, 1, 'r', False, None, None, None, None, 'An output of the last sweep or BP_EVAL saturated'),
    )),
    Register('POS_INDEX', 0x0A, 'r', 'Index of the position being measured', (
        Field('INDEX', 0, 16, 'r', False, None, None, None, None, ''),
    )),
    Register('ENC_COUNT', 0x0B, 'r', 'Live encoder count', (
        Field('COUNT', 0, 32, 'r', False, None, None, None, 'CW', ''),
    )),
    Register('ENC_ILLEGAL', 0x0C, 'r', 'Illegal encoder transitions since reset (saturating)', (
        Field('COUNT', 0, 16, 'r', False, None, None, None, None, ''),
    )),
    Register('ADC_LAST', 0x0D, 'r', 'Last ADC sample, sign-extended', (
        Field('SAMPLE', 0, 32, 'r', True, None, None, None, 'DW', ''),
    )),
    Register('ENC_INDEX_ERR', 0x0E, 'r', 'Index checks that found a wrong count, since reset', (
        Field('COUNT', 0, 16, 'r', False, None, None, None, None, ''),
    )),
    Register('ADC_OVERRUNS', 0x0F, 'r', 'ADC conversions missed (SPI front end), since reset', (
        Field('COUNT', 0, 16, 'r', False, None, None, None, None, ''),
    )),
    Register('NPOS', 0x10, 'rw', 'Positions per seek, 1 .. 4096', (
        Field('N', 0, 32, 'rw', False, None, 0x5A, None, 'PW + 1', ''),
    )),
    Register('STEP_INT', 0x11, 'rw', 'Position step in encoder counts, integer part (CPR / n)', (
        Field('COUNTS', 0, 32, 'rw', False, None, None, 'CPR / 90', 'CW', ''),
    )),
    Register('STEP_FRAC', 0x12, 'rw', 'Position step, fractional part in 2^-32 counts', (
        Field('FRAC', 0, 32, 'rw', False, None, None, '((CPR % 90) << 32) / 90', None, ''),
    )),
    Register('SETTLE_CLKS', 0x13, 'rw', 'Settling time after in-position, clocks', (
        Field('CLKS', 0, 32, 'rw', False, None, None, 'CLK_HZ / 2 * 5', None, ''),
    )),
    Register('WINDOW_N', 0x14, 'rw', 'Samples integrated per position', (
        Field('N', 0, 32, 'rw', False, None, 0x1F4, None, 'NW', ''),
    )),
    Register('STEP_HALF', 0x15, 'rw', 'Stepper pulse high and low time, clocks', (
        Field('CLKS', 0, 16, 'rw', False, None, 0x64, None, None, ''),
    )),
    Register('STABLE_CLKS', 0x16, 'rw', 'Clocks without encoder change that mean in position', (
        Field('CLKS', 0, 16, 'rw', False, None, None, 'CLK_HZ / 1000', None, ''),
    )),
    Register('INDEX_TIMEOUT', 0x17, 'rw', 'Clocks allowed to reach a position, 0 = none', (
        Field('CLKS', 0, 32, 'rw', False, None, None, 'CLK_HZ', None, ''),
    )),
    Register('ENC_FILTER', 0x18, 'rw', 'Encoder glitch filter: A, B, Z must hold a new level this many clocks', (
        Field('CLKS', 0, 32, 'rw', False, None, 0x0, None, 'FW', ''),
    )),
    Register('ENC_HOME_VALUE', 0x19, 'rw', 'Count given to the index position by homing', (
        Field('COUNT', 0, 32, 'rw', False, None, 0x0, None, 'CW', ''),
    )),
    Register('ADC_LIMIT', 0x1A, 'rw', 'Out-of-range threshold: samples with |y| > ADC_LIMIT are counted', (
        Field('LIMIT', 0, 32, 'rw', False, None, None, '(1 << (DW - 1)) - 1', 'DW', ''),
    )),
    Register('STATIC_WINDOWS', 0x1B, 'rw', 'Windows of a static recording (CTRL.RECORD), back to back, 1 .. 2^WINW; 0 ends it at once', (
        Field('N', 0, 32, 'rw', False, None, 0x0, None, 'WINW + 1', ''),
    )),
    Register('REC_POP', 0x21, 'w', "Write the head record's index to remove it", (
        Field('INDEX', 0, 16, 'w', False, None, None, None, None, ''),
    )),
    Register('BP_CAPS', 0x22, 'r', 'BP network formats (build parameters); 0 = no network', (
        Field('NMAX', 0, 8, 'r', False, 'bp_format.nmax', None, 'BP_NMAX', None, 'Neurons NMAX'),
        Field('WW', 8, 8, 'r', False, 'bp_format.ww', None, 'BP_WW', None, 'Weight width WW'),
        Field('XW', 16, 8, 'r', False, 'bp_format.xw', None, 'BP_XW', None, 'Input width XW'),
        Field('OW', 24, 8, 'r', False, 'bp_format.ow', None, 'BP_OW', None, 'Output width OW'),
    )),
    Register('BP_CAPS2', 0x23, 'r', 'BP network formats (build parameters)', (
        Field('HF', 0, 8, 'r', False, 'bp_format.hf', None, 'BP_HF', None, 'Hidden fraction bits HF'),
        Field('TF', 8, 8, 'r', False, 'bp_format.tf', None, 'BP_TF', None, 'Tanh fraction bits TF'),
        Field('FO', 16, 8, 'r', False, 'bp_format.fo', None, 'BP_FO', None, 'Output fraction bits FO'),
        Field('EF', 24, 8, 'r', False, 'bp_format.ef', None, 'BP_EF', None, 'Coefficient extra bits EF'),
    )),
    Register('BP_CAPS3', 0x24, 'r', 'BP network formats (build parameters)', (
        Field('TA', 0, 8, 'r', False, 'bp_format.ta', None, 'BP_TA', None, 'Tanh table index bits TA'),
        Field('HI', 8, 8, 'r', False, 'bp_format.hi', None, 'BP_HI', None, 'Table range 2^HI'),
    )),
    Register('BP_HIDDEN', 0x25, 'rw', 'Hidden neurons in use, 0 .. NMAX (larger writes give NMAX); 0 = no network (records carry no residual)', (
        Field('N', 0, 32, 'rw', False, None, 0x0, None, 'BP_NHW', ''),
    )),
    Register('BP_SHIFT', 0x26, 'rw', 'Network shifts', (
        Field('SH1', 0, 6, 'rw', False, None, 0x0, None, None, 'First-layer shift SH1'),
        Field('SH2', 8, 6, 'rw', False, None, 0x0, None, None, 'Output shift SH2'),
    )),
    Register('BP_B2_0', 0x27, 'rw', 'Output bias b2 [31:0] (ADC LSB, FO fraction bits)', (
        Field('B2', 0, 32, 'rw', True, 'bp.b2', 0x0, None, 'BP_OW', ''),
    )),
    Register('BP_B2_1', 0x28, 'rw', 'Output bias b2 [63:32] (bits from OW up are ignored, read sign-extended)', (
        Field('B2', 0, 32, 'rw', True, 'bp.b2', 0x0, None, 'BP_OW', ''),
    )),
    Register('BP_WEIGHT', 0x29, 'w', 'Write one weights-RAM word', (
        Field('VALUE', 0, 24, 'w', False, None, None, None, 'BP_WW', 'Value, s(WW)'),
        Field('ADDR', 24, 8, 'w', False, None, None, None, None, 'RAM address 4 j + f (f = 0 w1, 1 b1, 2 w2)'),
    )),
    Register('BP_GRID', 0x2A, 'rw', 'Sweep grid: 2^BP_GRID angles, 1 .. PW (0 gives 1, larger gives PW)', (
        Field('LOG2', 0, 5, 'rw', False, None, None, 'PW', None, ''),
    )),
    Register('BP_EVAL', 0x2B, 'w', 'Write an angle (2^32 = 360 deg): evaluate the network there', (
        Field('ANGLE', 0, 32, 'w', False, None, None, None, None, ''),
    )),
    Register('BP_OUT_0', 0x2C, 'r', 'Output of the last BP_EVAL [31:0] (ADC LSB, FO fraction bits)', (
        Field('WORD', 0, 32, 'r', True, 'bp.out', None, None, 'BP_OW', ''),
    )),
    Register('BP_OUT_1', 0x2D, 'r', 'Output of the last BP_EVAL [63:32] (sign-extended)', (
        Field('WORD', 0, 32, 'r', True, 'bp.out', None, None, 'BP_OW', ''),
    )),
    Register('BP_PEAK_ANGLE', 0x2E, 'r', 'Sweep: grid angle of the first largest output', (
        Field('WORD', 0, 32, 'r', False, 'bp.peak_angle', None, None, None, ''),
    )),
    Register('BP_PEAK_0', 0x2F, 'r', 'Sweep: the largest output [31:0]', (
        Field('WORD', 0, 32, 'r', True, 'bp.peak_y', None, None, 'BP_OW', ''),
    )),
    Register('ACC_X0', 0x30, 'r', 'Sum X [31:0] (K 2^G sum S cos theta)', (
        Field('WORD', 0, 32, 'r', True, 'acc.x', None, None, 'XW', ''),
    )),
    Register('ACC_X1', 0x31, 'r', 'Sum X [63:32]', (
        Field('WORD', 0, 32, 'r', True, 'acc.x', None, None, 'XW', ''),
    )),
    Register('ACC_X2', 0x32, 'r', 'Sum X [95:64] (sign-extended)', (
        Field('WORD', 0, 32, 'r', True, 'acc.x', None, None, 'XW', ''),
    )),
    Register('ACC_Y0', 0x33, 'r', 'Sum Y [31:0] (K 2^G sum S sin theta)', (
        Field('WORD', 0, 32, 'r', True, 'acc.y', None, None, 'XW', ''),
    )),
    Register('ACC_Y1', 0x34, 'r', 'Sum Y [63:32]', (
        Field('WORD', 0, 32, 'r', True, 'acc.y', None, None, 'XW', ''),
    )),
    Register('ACC_Y2', 0x35, 'r', 'Sum Y [95:64] (sign-extended)', (
        Field('WORD', 0, 32, 'r', True, 'acc.y', None, None, 'XW', ''),
    )),
    Register('ACC_N', 0x36, 'r', 'Records accumulated', (
        Field('WORD', 0, 32, 'r', False, 'acc.n', None, None, 'PW + 1', ''),
    )),
    Register('HEADING', 0x37, 'r', 'On-chip heading atan2(Y, X), 2^32 = 360 deg', (
        Field('WORD', 0, 32, 'r', False, 'acc.heading_raw', None, None, None, ''),
    )),
    Register('MAG0', 0x38, 'r', 'K |(X, Y)| [31:0]', (
        Field('WORD', 0, 32, 'r', False, 'acc.magnitude', None, None, 'MW', ''),
    )),
    Register('MAG1', 0x39, 'r', 'K |(X, Y)| [63:32]', (
        Field('WORD', 0, 32, 'r', False, 'acc.magnitude', None, None, 'MW', ''),
    )),
    Register('MAG2', 0x3A, 'r', 'K |(X, Y)| [95:64]', (
        Field('WORD', 0, 32, 'r', False, 'acc.magnitude', None, None, 'MW', ''),
    )),
    Register('BP_PEAK_1', 0x3B, 'r', 'Sweep: the largest output [63:32] (sign-extended)', (
        Field('WORD', 0, 32, 'r', True, 'bp.peak_y', None, None, 'BP_OW', ''),
    )),
    Register('REC_LEVEL', 0x40, 'r', 'Records waiting in the FIFO', (
        Field('LEVEL', 0, 32, 'r', False, None, None, None, 'LW', ''),
    )),
    Register('REC_0', 0x41, 'r', 'Head record: flags [15:0] and index [31:16] (0 while the FIFO is empty)', (
        Field('FLAG_MOVED', 0, 1, 'r', False, 'record.flags', None, None, None, 'The encoder changed during the window'),
        Field('FLAG_ILLEGAL', 1, 1, 'r', False, 'record.flags', None, None, None, 'An illegal encoder transition at this position'),
        Field('FLAG_INDEX_ERR', 2, 1, 'r', False, 'record.flags', None, None, None, 'An index check failed at this position'),
        Field('FLAG_OVERRUN', 3, 1, 'r', False, 'record.flags', None, None, None, 'An ADC conversion was missed at this position'),
        Field('FLAG_SATURATED', 4, 1, 'r', False, 'record.flags', None, None, None, 'Saturated samples in the window'),
        Field('FLAG_OUT_OF_RANGE', 5, 1, 'r', False, 'record.flags', None, None, None, 'Samples beyond ADC_LIMIT in the window'),
        Field('FLAG_RESIDUAL', 6, 1, 'r', False, 'record.flags', None, None, None, 'REC_15/16 hold the residual against the loaded network'),
        Field('FLAG_BP_SAT', 7, 1, 'r', False, 'record.flags', None, None, None, "The network's output saturated at this angle"),
        Field('FLAG_STATIC', 8, 1, 'r', False, 'record.flags', None, None, None, 'A window of a static recording (CTRL.RECORD): not accumulated'),
        Field('FLAG_DROPPED', 9, 1, 'r', False, 'record.flags', None, None, None, 'Static recording: windows before this one were dropped (the record path was full)'),
        Field('FLAGS_SPARE', 10, 6, 'r', False, 'record.flags', None, None, None, 'Spare flag bits (0 in this core)'),
        Field('INDEX', 16, 16, 'r', False, 'record.index', None, None, None, 'Position index (a static recording: the window number mod 2^16)'),
    )),
    Register('REC_1', 0x42, 'r', 'Head record: encoder count at the window centre', (
        Field('ENCODER', 0, 32, 'r', False, 'record.encoder', None, None, 'CW', ''),
    )),
    Register('REC_2', 0x43, 'r', 'Head record: encoder spread (max - min) over the window', (
        Field('SPREAD', 0, 32, 'r', False, 'record.spread', None, None, 'CW', ''),
    )),
    Register('REC_3', 0x44, 'r', 'Head record: samples N', (
        Field('N', 0, 32, 'r', False, 'record.n', None, None, 'NW', ''),
    )),
    Register('REC_4', 0x45, 'r', 'Head record: sum y [31:0]', (
        Field('SUM_Y', 0, 32, 'r', True, 'record.sum_y', None, None, 'SW', ''),
    )),
    Register('REC_5', 0x46, 'r', 'Head record: sum y [63:32] (sign-extended)', (
        Field('SUM_Y', 0, 32, 'r', True, 'record.sum_y', None, None, 'SW', ''),
    )),
    Register('REC_6', 0x47, 'r', 'Head record: sum y^2 [31:0]', (
        Field('SUM_Y2', 0, 32, 'r', False, 'record.sum_y2', None, None, 'QW', ''),
    )),
    Register('REC_7', 0x48, 'r', 'Head record: sum y^2 [63:32]', (
        Field('SUM_Y2', 0, 32, 'r', False, 'record.sum_y2', None, None, 'QW', ''),
    )),
    Register('REC_8', 0x49, 'r', 'Head record: sum y^2 [95:64]', (
        Field('SUM_Y2', 0, 32, 'r', False, 'record.sum_y2', None, None, 'QW', ''),
    )),
    Register('REC_9', 0x4A, 'r', 'Head record: smallest sample (sign-extended)', (
        Field('Y_MIN', 0, 32, 'r', True, 'record.y_min', None, None, 'DW', ''),
    )),
    Register('REC_10', 0x4B, 'r', 'Head record: largest sample (sign-extended)', (
        Field('Y_MAX', 0, 32, 'r', True, 'record.y_max', None, None, 'DW', ''),
    )),
    Register('REC_11', 0x4C, 'r', 'Head record: saturated samples', (
        Field('SATURATED', 0, 32, 'r', False, 'record.saturated', None, None, 'NW', ''),
    )),
    Register('REC_12', 0x4D, 'r', 'Head record: out-of-range samples (|y| > ADC_LIMIT)', (
        Field('OUT_OF_RANGE', 0, 32, 'r', False, 'record.out_of_range', None, None, 'NW', ''),
    )),
    Register('REC_13', 0x4E, 'r', "Head record: time stamp (sample counter at the window's first sample) [31:0]", (
        Field('TSTAMP', 0, 32, 'r', False, 'record.tstamp', None, None, 'TSW', ''),
    )),
    Register('REC_14', 0x4F, 'r', 'Head record: time stamp [63:32]', (
        Field('TSTAMP', 0, 32, 'r', False, 'record.tstamp', None, None, 'TSW', ''),
    )),
    Register('REC_15', 0x50, 'r', 'Head record: residual sum S 2^FO - N y(theta) against the network [31:0]', (
        Field('RESIDUAL', 0, 32, 'r', True, 'record.residual', None, None, 'RW', ''),
    )),
    Register('REC_16', 0x51, 'r', 'Head record: residual sum [63:32] (sign-extended)', (
        Field('RESIDUAL', 0, 32, 'r', True, 'record.residual', None, None, 'RW', ''),
    )),
    Register('STAT_SUM_S_0', 0x52, 'r', 'sum S, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.sum_s', None, None, 'SW + PW', ''),
    )),
    Register('STAT_SUM_S_1', 0x53, 'r', 'sum S, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.sum_s', None, None, 'SW + PW', ''),
    )),
    Register('STAT_X2_0', 0x54, 'r', 'K 2^G sum S cos 2 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.x2', None, None, 'XW', ''),
    )),
    Register('STAT_X2_1', 0x55, 'r', 'K 2^G sum S cos 2 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.x2', None, None, 'XW', ''),
    )),
    Register('STAT_X2_2', 0x56, 'r', 'K 2^G sum S cos 2 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.x2', None, None, 'XW', ''),
    )),
    Register('STAT_Y2_0', 0x57, 'r', 'K 2^G sum S sin 2 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.y2', None, None, 'XW', ''),
    )),
    Register('STAT_Y2_1', 0x58, 'r', 'K 2^G sum S sin 2 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.y2', None, None, 'XW', ''),
    )),
    Register('STAT_Y2_2', 0x59, 'r', 'K 2^G sum S sin 2 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.y2', None, None, 'XW', ''),
    )),
    Register('STAT_C1_0', 0x5A, 'r', 'K 2^U sum cos 1 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c1', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C1_1', 0x5B, 'r', 'K 2^U sum cos 1 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c1', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C1_2', 0x5C, 'r', 'K 2^U sum cos 1 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c1', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S1_0', 0x5D, 'r', 'K 2^U sum sin 1 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s1', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S1_1', 0x5E, 'r', 'K 2^U sum sin 1 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s1', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S1_2', 0x5F, 'r', 'K 2^U sum sin 1 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s1', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C2_0', 0x60, 'r', 'K 2^U sum cos 2 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c2', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C2_1', 0x61, 'r', 'K 2^U sum cos 2 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c2', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C2_2', 0x62, 'r', 'K 2^U sum cos 2 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c2', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S2_0', 0x63, 'r', 'K 2^U sum sin 2 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s2', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S2_1', 0x64, 'r', 'K 2^U sum sin 2 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s2', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S2_2', 0x65, 'r', 'K 2^U sum sin 2 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s2', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C3_0', 0x66, 'r', 'K 2^U sum cos 3 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c3', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C3_1', 0x67, 'r', 'K 2^U sum cos 3 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c3', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C3_2', 0x68, 'r', 'K 2^U sum cos 3 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c3', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S3_0', 0x69, 'r', 'K 2^U sum sin 3 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s3', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S3_1', 0x6A, 'r', 'K 2^U sum sin 3 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s3', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S3_2', 0x6B, 'r', 'K 2^U sum sin 3 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s3', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C4_0', 0x6C, 'r', 'K 2^U sum cos 4 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c4', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C4_1', 0x6D, 'r', 'K 2^U sum cos 4 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c4', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_C4_2', 0x6E, 'r', 'K 2^U sum cos 4 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.c4', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S4_0', 0x6F, 'r', 'K 2^U sum sin 4 theta, bits [31:0]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s4', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S4_1', 0x70, 'r', 'K 2^U sum sin 4 theta, bits [63:32]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s4', None, None, 'U + 2 + PW', ''),
    )),
    Register('STAT_S4_2', 0x71, 'r', 'K 2^U sum sin 4 theta, bits [95:64]', (
        Field('SUM', 0, 32, 'r', True, 'stat.s4', None, None, 'U + 2 + PW', ''),
    )),
)

VALUES: tuple[Value, ...] = (
    Value('info.id', False, 32, (('ID', 'MAGIC'),), None, 'Magic 0x4E534647 ("NSFG")'),
    Value('info.version', False, 32, (('VERSION', 'MINOR'), ('VERSION', 'MAJOR'),), None, 'Core version, major << 16 | minor'),
    Value('info.clk_hz', False, 32, (('CLK_HZ', 'HZ'),), None, 'Core clock frequency in Hz (build parameter)'),
    Value('info.cpr', False, 32, (('CPR', 'COUNTS'),), None, 'Encoder counts per revolution (build parameter)'),
    Value('info.iterations', False, 8, (('CAPS', 'ITER'),), None, 'CORDIC iterations'),
    Value('info.guard_bits', False, 8, (('CAPS', 'G'),), None, 'Guard bits G'),
    Value('info.sum_width', False, 8, (('CAPS', 'SW'),), None, 'Window-sum width SW'),
    Value('info.sample_width', False, 8, (('CAPS', 'DW'),), None, 'Sample width DW'),
    Value('info.adc_fs_uv', False, 32, (('ADC_FS_UV', 'UV'),), None, 'ADC full scale in microvolts (sample 2^(DW-1) = full scale)'),
    Value('info.unit_exp', False, 8, (('CAPS2', 'U'),), None, 'Unit exponent U (the unit vector is 2^U)'),
    Value('info.position_bits', False, 8, (('CAPS2', 'PW'),), None, 'Position bits PW (the accumulator holds 2^PW records)'),
    Value('info.angle_bits', False, 8, (('CAPS2', 'ZW'),), None, 'CORDIC angle bits ZW'),
    Value('bp_format.nmax', False, 8, (('BP_CAPS', 'NMAX'),), None, 'Neurons NMAX'),
    Value('bp_format.ww', False, 8, (('BP_CAPS', 'WW'),), None, 'Weight width WW'),
    Value('bp_format.xw', False, 8, (('BP_CAPS', 'XW'),), None, 'Input width XW'),
    Value('bp_format.ow', False, 8, (('BP_CAPS', 'OW'),), None, 'Output width OW'),
    Value('bp_format.hf', False, 8, (('BP_CAPS2', 'HF'),), None, 'Hidden fraction bits HF'),
    Value('bp_format.tf', False, 8, (('BP_CAPS2', 'TF'),), None, 'Tanh fraction bits TF'),
    Value('bp_format.fo', False, 8, (('BP_CAPS2', 'FO'),), None, 'Output fraction bits FO'),
    Value('bp_format.ef', False, 8, (('BP_CAPS2', 'EF'),), None, 'Coefficient extra bits EF'),
    Value('bp_format.ta', False, 8, (('BP_CAPS3', 'TA'),), None, 'Tanh table index bits TA'),
    Value('bp_format.hi', False, 8, (('BP_CAPS3', 'HI'),), None, 'Table range 2^HI'),
    Value('bp.b2', True, 64, (('BP_B2_0', 'B2'), ('BP_B2_1', 'B2'),), 'BP_OW', 'Output bias b2 (ADC LSB, FO fraction bits)'),
    Value('bp.out', True, 64, (('BP_OUT_0', 'WORD'), ('BP_OUT_1', 'WORD'),), 'BP_OW', 'Output of the last BP_EVAL (ADC LSB, FO fraction bits)'),
    Value('bp.peak_angle', False, 32, (('BP_PEAK_ANGLE', 'WORD'),), None, 'Sweep: grid angle of the first largest output'),
    Value('bp.peak_y', True, 64, (('BP_PEAK_0', 'WORD'), ('BP_PEAK_1', 'WORD'),), 'BP_OW', 'Sweep: the largest output'),
    Value('acc.x', True, 96, (('ACC_X0', 'WORD'), ('ACC_X1', 'WORD'), ('ACC_X2', 'WORD'),), 'XW', 'Sum X (K 2^G sum S cos theta)'),
    Value('acc.y', True, 96, (('ACC_Y0', 'WORD'), ('ACC_Y1', 'WORD'), ('ACC_Y2', 'WORD'),), 'XW', 'Sum Y (K 2^G sum S sin theta)'),
    Value('acc.n', False, 32, (('ACC_N', 'WORD'),), 'PW + 1', 'Records accumulated'),
    Value('acc.heading_raw', False, 32, (('HEADING', 'WORD'),), None, 'On-chip heading atan2(Y, X), 2^32 = 360 deg'),
    Value('acc.magnitude', False, 96, (('MAG0', 'WORD'), ('MAG1', 'WORD'), ('MAG2', 'WORD'),), 'MW', 'K |(X, Y)|'),
    Value('record.flags', False, 16, (('REC_0', 'FLAG_MOVED'), ('REC_0', 'FLAG_ILLEGAL'), ('REC_0', 'FLAG_INDEX_ERR'), ('REC_0', 'FLAG_OVERRUN'), ('REC_0', 'FLAG_SATURATED'), ('REC_0', 'FLAG_OUT_OF_RANGE'), ('REC_0', 'FLAG_RESIDUAL'), ('REC_0', 'FLAG_BP_SAT'), ('REC_0', 'FLAG_STATIC'), ('REC_0', 'FLAG_DROPPED'), ('REC_0', 'FLAGS_SPARE'),), None, 'The fields FLAG_MOVED .. FLAGS_SPARE of REC_0'),
    Value('record.index', False, 16, (('REC_0', 'INDEX'),), None, 'Position index (a static recording: the window number mod 2^16)'),
    Value('record.encoder', False, 32, (('REC_1', 'ENCODER'),), 'CW', 'Head record: encoder count at the window centre'),
    Value('record.spread', False, 32, (('REC_2', 'SPREAD'),), 'CW', 'Head record: encoder spread (max - min) over the window'),
    Value('record.n', False, 32, (('REC_3', 'N'),), 'NW', 'Head record: samples N'),
    Value('record.sum_y', True, 64, (('REC_4', 'SUM_Y'), ('REC_5', 'SUM_Y'),), 'SW', 'Head record: sum y'),
    Value('record.sum_y2', False, 96, (('REC_6', 'SUM_Y2'), ('REC_7', 'SUM_Y2'), ('REC_8', 'SUM_Y2'),), 'QW', 'Head record: sum y^2'),
    Value('record.y_min', True, 32, (('REC_9', 'Y_MIN'),), 'DW', 'Head record: smallest sample (sign-extended)'),
    Value('record.y_max', True, 32, (('REC_10', 'Y_MAX'),), 'DW', 'Head record: largest sample (sign-extended)'),
    Value('record.saturated', False, 32, (('REC_11', 'SATURATED'),), 'NW', 'Head record: saturated samples'),
    Value('record.out_of_range', False, 32, (('REC_12', 'OUT_OF_RANGE'),), 'NW', 'Head record: out-of-range samples (|y| > ADC_LIMIT)'),
    Value('record.tstamp', False, 64, (('REC_13', 'TSTAMP'), ('REC_14', 'TSTAMP'),), 'TSW', "Head record: time stamp (sample counter at the window's first sample)"),
    Value('record.residual', True, 64, (('REC_15', 'RESIDUAL'), ('REC_16', 'RESIDUAL'),), 'RW', 'Head record: residual sum S 2^FO - N y(theta) against the network'),
    Value('stat.sum_s', True, 64, (('STAT_SUM_S_0', 'SUM'), ('STAT_SUM_S_1', 'SUM'),), 'SW + PW', 'sum S'),
    Value('stat.x2', True, 96, (('STAT_X2_0', 'SUM'), ('STAT_X2_1', 'SUM'), ('STAT_X2_2', 'SUM'),), 'XW', 'K 2^G sum S cos 2 theta'),
    Value('stat.y2', True, 96, (('STAT_Y2_0', 'SUM'), ('STAT_Y2_1', 'SUM'), ('STAT_Y2_2', 'SUM'),), 'XW', 'K 2^G sum S sin 2 theta'),
    Value('stat.c1', True, 96, (('STAT_C1_0', 'SUM'), ('STAT_C1_1', 'SUM'), ('STAT_C1_2', 'SUM'),), 'U + 2 + PW', 'K 2^U sum cos 1 theta'),
    Value('stat.s1', True, 96, (('STAT_S1_0', 'SUM'), ('STAT_S1_1', 'SUM'), ('STAT_S1_2', 'SUM'),), 'U + 2 + PW', 'K 2^U sum sin 1 theta'),
    Value('stat.c2', True, 96, (('STAT_C2_0', 'SUM'), ('STAT_C2_1', 'SUM'), ('STAT_C2_2', 'SUM'),), 'U + 2 + PW', 'K 2^U sum cos 2 theta'),
    Value('stat.s2', True, 96, (('STAT_S2_0', 'SUM'), ('STAT_S2_1', 'SUM'), ('STAT_S2_2', 'SUM'),), 'U + 2 + PW', 'K 2^U sum sin 2 theta'),
    Value('stat.c3', True, 96, (('STAT_C3_0', 'SUM'), ('STAT_C3_1', 'SUM'), ('STAT_C3_2', 'SUM'),), 'U + 2 + PW', 'K 2^U sum cos 3 theta'),
    Value('stat.s3', True, 96, (('STAT_S3_0', 'SUM'), ('STAT_S3_1', 'SUM'), ('STAT_S3_2', 'SUM'),), 'U + 2 + PW', 'K 2^U sum sin 3 theta'),
    Value('stat.c4', True, 96, (('STAT_C4_0', 'SUM'), ('STAT_C4_1', 'SUM'), ('STAT_C4_2', 'SUM'),), 'U + 2 + PW', 'K 2^U sum cos 4 theta'),
    Value('stat.s4', True, 96, (('STAT_S4_0', 'SUM'), ('STAT_S4_1', 'SUM'), ('STAT_S4_2', 'SUM'),), 'U + 2 + PW', 'K 2^U sum sin 4 theta'),
)
