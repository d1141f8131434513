/* The memory of the emulated board (firmware/mcu/run_elf.py maps the same):
   flash at 0, RAM at 0x20000000. RAM is larger than most Cortex-M parts have,
   so that every scene links; docs/footprint.md gives what each ELF uses
   (.data + .bss + measured stack), which is what a real part must have. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 2M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 8M
}
STACK_SIZE = DEFINED(__stack_size) ? __stack_size : 16K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH
  .text : { *(.text .text.*) } > FLASH
  .rodata : { *(.rodata .rodata.*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  .init_array : {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  .data : ALIGN(4) {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : ALIGN(4) {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  .stack (NOLOAD) : ALIGN(8) {
    __stack_bottom = .;
    . += STACK_SIZE;
    __stack_top = .;
  } > RAM
  /DISCARD/ : { *(.comment) *(.ARM.attributes.discard) }
}
