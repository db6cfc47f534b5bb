/* Section layout shared by the Cortex-M boards. There is deliberately no heap section and no _sbrk:
 * a path to malloc fails to link. The stack grows down from the end of RAM; _stack_limit marks the
 * reserved region so the map shows what is left for it. */
ENTRY(Reset_Handler)

_stack_size = 0x4000;
_estack = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > CODE

  .text :
  {
    *(.text*)
    *(.rodata*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > CODE

  .ARM.exidx : { *(.ARM.exidx*) } > CODE

  _sidata = LOADADDR(.data);
  .data :
  {
    . = ALIGN(4);
    _sdata = .;
    *(.data*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > CODE

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    _sbss = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  ._stack (NOLOAD) :
  {
    . = ALIGN(8);
    _stack_limit = .;
    . = . + _stack_size;
  } > RAM
  ASSERT(_stack_limit + _stack_size <= _estack, "RAM overflow: no room left for the stack")
}
