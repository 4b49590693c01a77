/* Linker script for QEMU's mps2-an386 (ARM MPS2 + AN386: Cortex-M4 with FPU).
 * Code runs from ZBT SSRAM1 at 0x00000000 (the board's "flash"), data lives in
 * SSRAM2/3 at 0x20000000. The regions are the board's; the firmware's budget
 * (64 KiB flash, 16 KiB RAM) is checked by the ctest test fw.size_budget.
 * No heap: there is no heap section, and linking fails if malloc is pulled in. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Main stack (MSP), counted in the RAM figure: .stack is a NOLOAD section. */
ZTRACK_STACK_SIZE = DEFINED(ZTRACK_STACK_SIZE) ? ZTRACK_STACK_SIZE : 0x1800;

SECTIONS
{
  .isr_vector ORIGIN(FLASH) :
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text :
  {
    . = ALIGN(4);
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  /* Initialised data: stored after the code, copied to RAM by Reset_Handler. */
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

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_bottom__ = .;
    . = . + ZTRACK_STACK_SIZE;
    . = ALIGN(8);
    __stack_top__ = .;
  } > RAM

  /DISCARD/ : { *(.fini_array*) *(.dtors*) }
}

ASSERT(!DEFINED(malloc) && !DEFINED(_malloc_r), "heap allocator linked")
ASSERT(!DEFINED(_sbrk) && !DEFINED(_sbrk_r), "heap allocator linked (sbrk)")
