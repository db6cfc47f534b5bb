/* Arm MPS2 AN386 (Cortex-M4F) as modelled by QEMU: 4 MiB ZBT SSRAM1 for code at 0, 4 MiB SSRAM2/3 for data.
 * QEMU -kernel loads the ELF at its link address and boots from the vector table at 0 (VTOR = 0). */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE cortex_m_sections.ld
