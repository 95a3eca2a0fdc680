/* Text output over Arm semihosting (QEMU -semihosting), buffered; and the exit call. */
#ifndef IO_H
#define IO_H

#include <stdint.h>

void io_puts(const char *s);
void io_hex(uint32_t v);  /* 8 lower-case hex digits */
void io_dec(uint32_t v);
void io_flush(void);
void io_exit(int code);   /* semihosting SYS_EXIT: 0 success, else failure */

#endif
