/* Reset handler and vector table for the Cortex-M4F of QEMU's mps2-an386: copy .data, zero
 * .bss, enable the FPU (CP10/CP11 full access) before any floating-point instruction, run
 * main, exit through semihosting with its result. */
#include "io.h"
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);

void Reset_Handler(void);
void Default_Handler(void);

/* Not turned into memcpy/memset calls: there is no libc (-nostdlib). */
__attribute__((optimize("no-tree-loop-distribute-patterns"))) void Reset_Handler(void) {
    uint32_t *src = &_sidata, *dst = &_sdata;
    while (dst < &_edata) {
        *dst++ = *src++;
    }
    for (dst = &_sbss; dst < &_ebss; dst++) {
        *dst = 0u;
    }
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20; /* SCB->CPACR: CP10, CP11 */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    io_exit(main());
}

void Default_Handler(void) {
    io_exit(1);
}

/* Initial stack pointer, reset, NMI, HardFault, MemManage, BusFault, UsageFault. */
__attribute__((section(".vectors"), used)) static void (*const vectors[])(void) = {
    (void (*)(void))(uintptr_t)&_estack,
    Reset_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
};
