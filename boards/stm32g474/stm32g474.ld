/* Linker script of the STM32G474 image (RM0440 §2.2.2 memory map; the
 * G474xE: 512 KiB flash, 128 KiB SRAM = SRAM1 80 KiB + SRAM2 16 KiB at
 * 0x2000 0000 and the 32 KiB CCM SRAM, also at 0x1000 0000 on the code
 * bus).
 *
 * The hot path, the gateway loop, the model and the CAN codecs, runs from
 * CCM SRAM: zero wait states where flash needs four at 170 MHz (and the
 * accelerator's misses would make the tick's time depend on its history).
 * Its code is copied there from flash by Reset_Handler. No heap: nothing
 * provides _sbrk, so a malloc pulled in fails the link. */

MEMORY
{
  FLASH  (rx)  : ORIGIN = 0x08000000, LENGTH = 512K
  CCMRAM (rwx) : ORIGIN = 0x10000000, LENGTH = 32K
  RAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 96K
}

__stack_size__ = DEFINED(__stack_size__) ? __stack_size__ : 8K;

ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector : ALIGN(512)
  {
    __vectors_start__ = .;
    KEEP(*(.isr_vector))
  } > FLASH

  .ccmram : ALIGN(4)
  {
    __ccm_start__ = .;
    *libhycol_fw_loop.a:*(.text .text.*)
    *libhycol_fw_can.a:*(.text .text.*)
    *libhycol_fw_model.a:model_f32.c.obj(.text .text.*)
    *libhycol_fw_model.a:mlp_f32.c.obj(.text .text.*)
    *libhycol_fw_model.a:fast_math_f32.c.obj(.text .text.*)
    /* the float tables' written-out kinematics and network layers
     * (hycol generate); their tables stay in flash (.rodata) */
    *libhycol_model_*.a:*_f32.c.obj(.text .text.*)
    *libhycol_stm32g474_drivers.a:fdcan.c.obj(.text .text.*)
    *libhycol_stm32g474_drivers.a:fdcan_message_ram.c.obj(.text .text.*)
    *can_board.c.obj(.text .text.*)
    *timers.c.obj(.text .text.*)
    *watchdog.c.obj(.text .text.*)
    /* what the hot path calls in the toolchain's libraries: libgcc's 64-bit
     * division, newlib's memcpy and memset. libm's sinf and cosf stay in
     * flash: only hycol_sincosf's fallback beyond |x| = 128 calls them,
     * and the model refuses |q| > HYCOL_MAX_ABS_Q = 100 first. */
    *libgcc.a:*(.text .text.*)
    *_nano.a:lib_a-memcpy.o(.text .text.*)
    *_nano.a:lib_a-memset.o(.text .text.*)
    *(.ccmram .ccmram.*)
    . = ALIGN(4);
    __ccm_end__ = .;
  } > CCMRAM AT > FLASH
  __ccm_load__ = LOADADDR(.ccmram);

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx :
  {
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
  } > FLASH

  .data : ALIGN(4)
  {
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start__ = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  .stack (ORIGIN(RAM) + LENGTH(RAM) - __stack_size__) (NOLOAD) :
  {
    __stack_limit__ = .;
    . += __stack_size__;
    __stack_top__ = .;
  } > RAM

  ASSERT(__bss_end__ <= __stack_limit__, "RAM overflow: .data + .bss do not leave room for the stack")
}
