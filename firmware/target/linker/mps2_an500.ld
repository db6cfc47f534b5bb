/* Arm MPS2 AN500 (Cortex-M7) as modelled by QEMU: same ZBT SSRAM layout as AN386. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE cortex_m_sections.ld
