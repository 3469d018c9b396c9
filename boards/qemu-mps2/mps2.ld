/* Linker script for QEMU mps2-an385 (Cortex-M3) and mps2-an386 (Cortex-M4F).
 *
 * Both FPGA images have the same memory map (QEMU hw/arm/mps2.c, Arm AN385 /
 * AN386): SSRAM1, 4 MiB at 0x00000000, holds the code ("flash": the vector
 * table is read from address 0 at reset, VTOR = 0); SSRAM2/3, 4 MiB at
 * 0x20000000, is the data RAM. The stack (HYCOL_STACK_SIZE, default 16 KiB)
 * sits at the top of RAM; the newlib heap runs from the end of .bss up to
 * the stack. */

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

__stack_size__ = DEFINED(__stack_size__) ? __stack_size__ : 16K;

ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array : ALIGN(4)
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array : ALIGN(4)
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array : ALIGN(4)
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    PROVIDE_HIDDEN(__fini_array_end = .);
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

  /* newlib's _sbrk starts the heap at `end`. */
  . = ALIGN(8);
  end = .;
  _end = .;
  __end__ = .;

  .stack (ORIGIN(RAM) + LENGTH(RAM) - __stack_size__) (NOLOAD) :
  {
    __stack_limit__ = .;
    . += __stack_size__;
    __stack_top__ = .;
  } > RAM

  __heap_limit = __stack_limit__;
  ASSERT(end <= __stack_limit__, "RAM overflow: .data + .bss do not leave room for the stack")

  /DISCARD/ : { *(.ARM.attributes.discard) }
}
