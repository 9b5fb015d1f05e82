// SPDX-License-Identifier: Apache-2.0
/* Word addresses of the nsfpga registers, for firmware that talks the serial
 * protocol (docs/protocol.md): a frame carries word addresses, and word address =
 * byte offset / 4 of nsfpga_t in nsfpga_regs.h (NSFPGA_WORD(reg) computes it).
 * Generated from regmap/nsfpga.rdl by tools/regmap.py (`make regmap`); do not edit. */
#ifndef NSFPGA_WORDS_H
#define NSFPGA_WORDS_H

#include <stddef.h>

#include "nsfpga_regs.h"

#define NSFPGA_ID_MAGIC 0x4E534647u
#define NSFPGA_VERSION 0x00020001u
#define NSFPGA_NREGS 128u
#define NSFPGA_WORD(reg) (offsetof(nsfpga_t, reg) / 4u)

#define NSFPGA_WORD_ID             0x00u
#define NSFPGA_WORD_VERSION        0x01u
#define NSFPGA_WORD_CLK_HZ         0x02u
#define NSFPGA_WORD_CPR            0x03u
#define NSFPGA_WORD_CAPS           0x04u
#define NSFPGA_WORD_ADC_FS_UV      0x05u
#define NSFPGA_WORD_SCRATCH        0x06u
#define NSFPGA_WORD_CAPS2          0x07u
#define NSFPGA_WORD_CTRL           0x08u
#define NSFPGA_WORD_STATUS         0x09u
#define NSFPGA_WORD_POS_INDEX      0x0Au
#define NSFPGA_WORD_ENC_COUNT      0x0Bu
#define NSFPGA_WORD_ENC_ILLEGAL    0x0Cu
#define NSFPGA_WORD_ADC_LAST       0x0Du
#define NSFPGA_WORD_ENC_INDEX_ERR  0x0Eu
#define NSFPGA_WORD_ADC_OVERRUNS   0x0Fu
#define NSFPGA_WORD_NPOS           0x10u
#define NSFPGA_WORD_STEP_INT       0x11u
#define NSFPGA_WORD_STEP_FRAC      0x12u
#define NSFPGA_WORD_SETTLE_CLKS    0x13u
#define NSFPGA_WORD_WINDOW_N       0x14u
#define NSFPGA_WORD_STEP_HALF      0x15u
#define NSFPGA_WORD_STABLE_CLKS    0x16u
#define NSFPGA_WORD_INDEX_TIMEOUT  0x17u
#define NSFPGA_WORD_ENC_FILTER     0x18u
#define NSFPGA_WORD_ENC_HOME_VALUE 0x19u
#define NSFPGA_WORD_ADC_LIMIT      0x1Au
#define NSFPGA_WORD_STATIC_WINDOWS 0x1Bu
#define NSFPGA_WORD_REC_POP        0x21u
#define NSFPGA_WORD_BP_CAPS        0x22u
#define NSFPGA_WORD_BP_CAPS2       0x23u
#define NSFPGA_WORD_BP_CAPS3       0x24u
#define NSFPGA_WORD_BP_HIDDEN      0x25u
#define NSFPGA_WORD_BP_SHIFT       0x26u
#define NSFPGA_WORD_BP_B2_0        0x27u
#define NSFPGA_WORD_BP_B2_1        0x28u
#define NSFPGA_WORD_BP_WEIGHT      0x29u
#define NSFPGA_WORD_BP_GRID        0x2Au
#define NSFPGA_WORD_BP_EVAL        0x2Bu
#define NSFPGA_WORD_BP_OUT_0       0x2Cu
#define NSFPGA_WORD_BP_OUT_1       0x2Du
#define NSFPGA_WORD_BP_PEAK_ANGLE  0x2Eu
#define NSFPGA_WORD_BP_PEAK_0      0x2Fu
#define NSFPGA_WORD_ACC_X0         0x30u
#define NSFPGA_WORD_ACC_X1         0x31u
#define NSFPGA_WORD_ACC_X2         0x32u
#define NSFPGA_WORD_ACC_Y0         0x33u
#define NSFPGA_WORD_ACC_Y1         0x34u
#define NSFPGA_WORD_ACC_Y2         0x35u
#define NSFPGA_WORD_ACC_N          0x36u
#define NSFPGA_WORD_HEADING        0x37u
#define NSFPGA_WORD_MAG0           0x38u
#define NSFPGA_WORD_MAG1           0x39u
#define NSFPGA_WORD_MAG2           0x3Au
#define NSFPGA_WORD_BP_PEAK_1      0x3Bu
#define NSFPGA_WORD_REC_LEVEL      0x40u
#define NSFPGA_WORD_REC_0          0x41u
#define NSFPGA_WORD_REC_1          0x42u
#define NSFPGA_WORD_REC_2          0x43u
#define NSFPGA_WORD_REC_3          0x44u
#define NSFPGA_WORD_REC_4          0x45u
#define NSFPGA_WORD_REC_5          0x46u
#define NSFPGA_WORD_REC_6          0x47u
#define NSFPGA_WORD_REC_7          0x48u
#define NSFPGA_WORD_REC_8          0x49u
#define NSFPGA_WORD_REC_9          0x4Au
#define NSFPGA_WORD_REC_10         0x4Bu
#define NSFPGA_WORD_REC_11         0x4Cu
#define NSFPGA_WORD_REC_12         0x4Du
#define NSFPGA_WORD_REC_13         0x4Eu
#define NSFPGA_WORD_REC_14         0x4Fu
#define NSFPGA_WORD_REC_15         0x50u
#define NSFPGA_WORD_REC_16         0x51u
#define NSFPGA_WORD_STAT_SUM_S_0   0x52u
#define NSFPGA_WORD_STAT_SUM_S_1   0x53u
#define NSFPGA_WORD_STAT_X2_0      0x54u
#define NSFPGA_WORD_STAT_X2_1      0x55u
#define NSFPGA_WORD_STAT_X2_2      0x56u
#define NSFPGA_WORD_STAT_Y2_0      0x57u
#define NSFPGA_WORD_STAT_Y2_1      0x58u
#define NSFPGA_WORD_STAT_Y2_2      0x59u
#define NSFPGA_WORD_STAT_C1_0      0x5Au
#define NSFPGA_WORD_STAT_C1_1      0x5Bu
#define NSFPGA_WORD_STAT_C1_2      0x5Cu
#define NSFPGA_WORD_STAT_S1_0      0x5Du
#define NSFPGA_WORD_STAT_S1_1      0x5Eu
#define NSFPGA_WORD_STAT_S1_2      0x5Fu
#define NSFPGA_WORD_STAT_C2_0      0x60u
#define NSFPGA_WORD_STAT_C2_1      0x61u
#define NSFPGA_WORD_STAT_C2_2      0x62u
#define NSFPGA_WORD_STAT_S2_0      0x63u
#define NSFPGA_WORD_STAT_S2_1      0x64u
#define NSFPGA_WORD_STAT_S2_2      0x65u
#define NSFPGA_WORD_STAT_C3_0      0x66u
#define NSFPGA_WORD_STAT_C3_1      0x67u
#define NSFPGA_WORD_STAT_C3_2      0x68u
#define NSFPGA_WORD_STAT_S3_0      0x69u
#define NSFPGA_WORD_STAT_S3_1      0x6Au
#define NSFPGA_WORD_STAT_S3_2      0x6Bu
#define NSFPGA_WORD_STAT_C4_0      0x6Cu
#define NSFPGA_WORD_STAT_C4_1      0x6Du
#define NSFPGA_WORD_STAT_C4_2      0x6Eu
#define NSFPGA_WORD_STAT_S4_0      0x6Fu
#define NSFPGA_WORD_STAT_S4_1      0x70u
#define NSFPGA_WORD_STAT_S4_2      0x71u

#endif /* NSFPGA_WORDS_H */
