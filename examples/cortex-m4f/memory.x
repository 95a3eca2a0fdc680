/* Cortex-M4F memory map for QEMU's mps2-an386 (code SSRAM at 0x0, data SSRAM at 0x20000000),
   sized like a small MCU (256 KiB flash, 64 KiB RAM): the link fails if the firmware outgrows it. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   : ORIGIN = 0x20000000, LENGTH = 64K
}
