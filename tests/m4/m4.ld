/* Linker script of the bare-metal test images of libuavjam for QEMU's mps2-an386 board
 * (Cortex-M4F): 4 MiB of code memory (SSRAM1) at 0x00000000, 4 MiB of data memory
 * (SSRAM2/3) at 0x20000000. Used by mk/m4.mk. */
ENTRY(uj_reset)
MEMORY {
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 4M
}
__stack_top = ORIGIN(RAM) + LENGTH(RAM);
SECTIONS {
  .text : {
    KEEP(*(.vectors))
    /* the library's code and the C library's memory helpers it calls, contiguous: the
     * range whose instructions tests/m4/icount.sh counts */
    __uj_lib_text_start = .;
    *libuavjam.a:*(.text .text.*)
    *libc_nano.a:lib_a-mem*.o(.text .text.*)
    __uj_lib_text_end = .;
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  __data_load = LOADADDR(.data);
  .data : {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) : {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  /* the stack grows down from __stack_top; uj_stack_fill paints what lies below it */
  __heap_start = .;
}
