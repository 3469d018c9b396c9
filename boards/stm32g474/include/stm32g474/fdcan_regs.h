/* The STM32G474's FDCAN register block: the addresses, offsets and bits the
 * driver uses, nothing else. From RM0440 §44.4 "FDCAN registers" (the
 * register map table closing it) and §2.2 "Memory organization" (the
 * peripheral address table); no vendor header is involved.
 *
 * Offsets are in bytes from an instance's base, as in the reference manual's
 * register map, so each line can be checked against the table by eye; the
 * driver sees the block as volatile uint32_t words and indexes it with
 * STM32G474_FDCAN_WORD(offset). Bit positions are the RM's, as shifts.
 *
 * Plain integers only (no pointer casts): this header is included by C++
 * host tests that build their own register block in memory. */
#ifndef STM32G474_FDCAN_REGS_H
#define STM32G474_FDCAN_REGS_H

/* Base addresses (RM0440 §2.2, APB1). The instances are 0x400 apart; the
 * message RAM (SRAMCAN) is a separate 1 KB block holding one fixed 0x350-byte
 * area per instance (fdcan_message_ram.h). */
#define STM32G474_FDCAN1_BASE 0x40006400u
#define STM32G474_FDCAN2_BASE 0x40006800u
#define STM32G474_FDCAN3_BASE 0x40006C00u
#define STM32G474_SRAMCAN_BASE 0x4000A400u

/* Word index of a register in a block given as volatile uint32_t*. */
#define STM32G474_FDCAN_WORD(offset) ((offset) / 4u)

/* Register offsets (RM0440 §44.4, register map). */
#define STM32G474_FDCAN_CREL 0x000u   /* core release (read-only) */
#define STM32G474_FDCAN_ENDN 0x004u   /* endian test value, reads 0x87654321 */
#define STM32G474_FDCAN_DBTP 0x00Cu   /* data bit timing and prescaler */
#define STM32G474_FDCAN_TEST 0x010u   /* test modes (unused: CCCR.TEST stays 0) */
#define STM32G474_FDCAN_RWD 0x014u    /* RAM watchdog */
#define STM32G474_FDCAN_CCCR 0x018u   /* CC control */
#define STM32G474_FDCAN_NBTP 0x01Cu   /* nominal bit timing and prescaler */
#define STM32G474_FDCAN_TSCC 0x020u   /* timestamp counter configuration */
#define STM32G474_FDCAN_TSCV 0x024u   /* timestamp counter value */
#define STM32G474_FDCAN_TOCC 0x028u   /* timeout counter configuration */
#define STM32G474_FDCAN_TOCV 0x02Cu   /* timeout counter value */
#define STM32G474_FDCAN_ECR 0x040u    /* error counters */
#define STM32G474_FDCAN_PSR 0x044u    /* protocol status */
#define STM32G474_FDCAN_TDCR 0x048u   /* transmitter delay compensation */
#define STM32G474_FDCAN_IR 0x050u     /* interrupt flags (write 1 to clear) */
#define STM32G474_FDCAN_IE 0x054u     /* interrupt enable */
#define STM32G474_FDCAN_ILS 0x058u    /* interrupt line select */
#define STM32G474_FDCAN_ILE 0x05Cu    /* interrupt line enable */
#define STM32G474_FDCAN_RXGFC 0x080u  /* global filter configuration */
#define STM32G474_FDCAN_XIDAM 0x084u  /* extended id AND mask */
#define STM32G474_FDCAN_HPMS 0x088u   /* high-priority message status */
#define STM32G474_FDCAN_RXF0S 0x090u  /* RX FIFO 0 status */
#define STM32G474_FDCAN_RXF0A 0x094u  /* RX FIFO 0 acknowledge */
#define STM32G474_FDCAN_RXF1S 0x098u  /* RX FIFO 1 status */
#define STM32G474_FDCAN_RXF1A 0x09Cu  /* RX FIFO 1 acknowledge */
#define STM32G474_FDCAN_TXBC 0x0C0u   /* TX buffer configuration */
#define STM32G474_FDCAN_TXFQS 0x0C4u  /* TX FIFO/queue status */
#define STM32G474_FDCAN_TXBRP 0x0C8u  /* TX buffer request pending */
#define STM32G474_FDCAN_TXBAR 0x0CCu  /* TX buffer add request */
#define STM32G474_FDCAN_TXBCR 0x0D0u  /* TX buffer cancellation request */
#define STM32G474_FDCAN_TXBTO 0x0D4u  /* TX buffer transmission occurred */
#define STM32G474_FDCAN_TXBCF 0x0D8u  /* TX buffer cancellation finished */
#define STM32G474_FDCAN_TXBTIE 0x0DCu /* TX buffer transmission interrupt enable */
#define STM32G474_FDCAN_TXBCIE 0x0E0u /* TX buffer cancellation interrupt enable */
#define STM32G474_FDCAN_TXEFS 0x0E4u  /* TX event FIFO status */
#define STM32G474_FDCAN_TXEFA 0x0E8u  /* TX event FIFO acknowledge */
/* Only in FDCAN1's block (the "FDCAN config" area at 0x40006500): the kernel
 * clock divider shared by all three instances, writable only while FDCAN1
 * is in INIT with CCE. Reset value 0 = divide by 1; this driver leaves it
 * there and takes the divided clock as its kernel_hz. */
#define STM32G474_FDCAN_CKDIV 0x100u

/* Words a host test needs for a whole block, CKDIV included. */
#define STM32G474_FDCAN_REGS_WORDS (STM32G474_FDCAN_WORD(STM32G474_FDCAN_CKDIV) + 1u)

/* CCCR (reset 0x00000001: INIT set). CCE and the configuration bits are
 * writable only while INIT is 1; clearing INIT clears CCE. */
#define STM32G474_FDCAN_CCCR_INIT (1u << 0)
#define STM32G474_FDCAN_CCCR_CCE (1u << 1)
#define STM32G474_FDCAN_CCCR_ASM (1u << 2)
#define STM32G474_FDCAN_CCCR_CSA (1u << 3)
#define STM32G474_FDCAN_CCCR_CSR (1u << 4)
#define STM32G474_FDCAN_CCCR_MON (1u << 5)
#define STM32G474_FDCAN_CCCR_DAR (1u << 6)
#define STM32G474_FDCAN_CCCR_TEST (1u << 7)
#define STM32G474_FDCAN_CCCR_FDOE (1u << 8) /* FD operation */
#define STM32G474_FDCAN_CCCR_BRSE (1u << 9) /* bit-rate switching for transmissions */
#define STM32G474_FDCAN_CCCR_PXHD (1u << 12)
#define STM32G474_FDCAN_CCCR_EFBI (1u << 13)
#define STM32G474_FDCAN_CCCR_TXP (1u << 14)
#define STM32G474_FDCAN_CCCR_NISO (1u << 15)

/* NBTP (reset 0x06000A03): every field holds its value minus one.
 * NSJW 31:25, NBRP 24:16, NTSEG1 15:8, NTSEG2 6:0. */
#define STM32G474_FDCAN_NBTP_NSJW_SHIFT 25u
#define STM32G474_FDCAN_NBTP_NBRP_SHIFT 16u
#define STM32G474_FDCAN_NBTP_NTSEG1_SHIFT 8u
#define STM32G474_FDCAN_NBTP_NTSEG2_SHIFT 0u

/* DBTP (reset 0x00000A33): fields minus one. TDC 23, DBRP 20:16,
 * DTSEG1 12:8, DTSEG2 7:4, DSJW 3:0. */
#define STM32G474_FDCAN_DBTP_RESET 0x00000A33u
#define STM32G474_FDCAN_DBTP_TDC (1u << 23)
#define STM32G474_FDCAN_DBTP_DBRP_SHIFT 16u
#define STM32G474_FDCAN_DBTP_DTSEG1_SHIFT 8u
#define STM32G474_FDCAN_DBTP_DTSEG2_SHIFT 4u
#define STM32G474_FDCAN_DBTP_DSJW_SHIFT 0u

/* TDCR (reset 0): TDCO 14:8 and TDCF 6:0, both in mtq (kernel clock
 * periods), not minus one. */
#define STM32G474_FDCAN_TDCR_TDCO_SHIFT 8u
#define STM32G474_FDCAN_TDCR_TDCF_SHIFT 0u

/* ECR (read-only; reading clears CEL): TEC 7:0, REC 14:8, RP 15, CEL 23:16. */
#define STM32G474_FDCAN_ECR_TEC_MASK 0xFFu
#define STM32G474_FDCAN_ECR_REC_SHIFT 8u
#define STM32G474_FDCAN_ECR_REC_MASK 0x7Fu
#define STM32G474_FDCAN_ECR_RP (1u << 15)
#define STM32G474_FDCAN_ECR_CEL_SHIFT 16u
#define STM32G474_FDCAN_ECR_CEL_MASK 0xFFu

/* PSR (reset 0x00000707; reading sets LEC and DLEC to 7, "no change"):
 * LEC 2:0, ACT 4:3, EP 5, EW 6, BO 7, DLEC 10:8. */
#define STM32G474_FDCAN_PSR_LEC_MASK 0x7u
#define STM32G474_FDCAN_PSR_LEC_NONE 0u      /* no error since the last read */
#define STM32G474_FDCAN_PSR_LEC_NO_CHANGE 7u /* nothing on the bus since the last read */
#define STM32G474_FDCAN_PSR_EP (1u << 5)
#define STM32G474_FDCAN_PSR_EW (1u << 6)
#define STM32G474_FDCAN_PSR_BO (1u << 7)
#define STM32G474_FDCAN_PSR_DLEC_SHIFT 8u /* data phase of BRS frames, LEC's coding */

/* IR (reset 0; write 1 to clear) and IE share the layout. */
#define STM32G474_FDCAN_IR_RF0N (1u << 0) /* RX FIFO 0 new message */
#define STM32G474_FDCAN_IR_RF0F (1u << 1) /* RX FIFO 0 full */
#define STM32G474_FDCAN_IR_RF0L (1u << 2) /* RX FIFO 0 message lost */
#define STM32G474_FDCAN_IR_RF1N (1u << 3)
#define STM32G474_FDCAN_IR_RF1F (1u << 4)
#define STM32G474_FDCAN_IR_RF1L (1u << 5)
#define STM32G474_FDCAN_IR_ELO (1u << 16) /* error logging overflow (CEL passed 255) */
#define STM32G474_FDCAN_IR_EP (1u << 17)
#define STM32G474_FDCAN_IR_EW (1u << 18)
#define STM32G474_FDCAN_IR_BO (1u << 19)
#define STM32G474_FDCAN_IR_ALL 0x00FFFFFFu /* bits 23:0 are defined */

/* RXGFC (reset 0): LSE 27:24 (0..8), LSS 20:16 (0..28), F0OM 9, F1OM 8
 * (0 = blocking: a full FIFO drops the new frame and flags RFxL),
 * ANFS 5:4, ANFE 3:2, RRFS 1, RRFE 0. */
#define STM32G474_FDCAN_RXGFC_LSE_SHIFT 24u
#define STM32G474_FDCAN_RXGFC_LSS_SHIFT 16u
#define STM32G474_FDCAN_RXGFC_F0OM (1u << 9)
#define STM32G474_FDCAN_RXGFC_F1OM (1u << 8)
#define STM32G474_FDCAN_RXGFC_ANFS_SHIFT 4u
#define STM32G474_FDCAN_RXGFC_ANFE_SHIFT 2u
#define STM32G474_FDCAN_RXGFC_RRFS (1u << 1)
#define STM32G474_FDCAN_RXGFC_RRFE (1u << 0)

/* XIDAM (reset 0x1FFFFFFF: the mask compares every id bit). */
#define STM32G474_FDCAN_XIDAM_ALL 0x1FFFFFFFu

/* RXF0S / RXF1S: FxFL 3:0 (0..3), FxGI 9:8, FxPI 17:16, FxF 24, RFxL 25.
 * RXF0A / RXF1A: FxAI 2:0, the index of the element just read. */
#define STM32G474_FDCAN_RXFS_FILL_MASK 0xFu
#define STM32G474_FDCAN_RXFS_GET_SHIFT 8u
#define STM32G474_FDCAN_RXFS_INDEX_MASK 0x3u

/* TXBC (reset 0): TFQM 24, 0 = FIFO (sent in order), 1 = queue (by id). */
#define STM32G474_FDCAN_TXBC_TFQM (1u << 24)

/* TXFQS (reset 0x00000003): TFFL 2:0, TFGI 9:8, TFQPI 17:16, TFQF 21. */
#define STM32G474_FDCAN_TXFQS_FREE_MASK 0x7u
#define STM32G474_FDCAN_TXFQS_PUT_SHIFT 16u
#define STM32G474_FDCAN_TXFQS_INDEX_MASK 0x3u
#define STM32G474_FDCAN_TXFQS_TFQF (1u << 21)

#endif /* STM32G474_FDCAN_REGS_H */
