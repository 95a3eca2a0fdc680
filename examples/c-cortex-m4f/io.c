/* See io.h. Semihosting calls are `bkpt 0xab` with the operation in r0 and its argument in
 * r1 (Arm semihosting specification): SYS_OPEN (0x01) of ":tt" for writing is the host's
 * stdout (as cortex-m-semihosting's hstdout), SYS_WRITE (0x05) writes to it, SYS_EXIT
 * (0x18) ends the QEMU run. */
#include "io.h"

static char buf[1024];
static unsigned len;

static uint32_t semihost(uint32_t op, const void *arg) {
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static uint32_t out_handle;
static int out_open;

void io_flush(void) {
    if (!out_open) {
        static const char tt[] = ":tt";
        const uint32_t args[3] = {(uint32_t)(uintptr_t)tt, 4u /* "w" */, 3u};
        out_handle = semihost(0x01u, args);
        out_open = 1;
    }
    if (len > 0u) {
        const uint32_t args[3] = {out_handle, (uint32_t)(uintptr_t)buf, len};
        (void)semihost(0x05u, args);
        len = 0u;
    }
}

static void put(char c) {
    if (len >= sizeof buf) {
        io_flush();
    }
    buf[len++] = c;
}

void io_puts(const char *s) {
    while (*s != '\0') {
        put(*s++);
    }
}

void io_hex(uint32_t v) {
    static const char digits[] = "0123456789abcdef";
    int i;
    for (i = 7; i >= 0; i--) {
        put(digits[(v >> (4 * i)) & 0xfu]);
    }
}

void io_dec(uint32_t v) {
    char tmp[10];
    int n = 0;
    do {
        tmp[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    while (n > 0) {
        put(tmp[--n]);
    }
}

void io_exit(int code) {
    /* ADP_Stopped_ApplicationExit (0x20026): QEMU exits 0; RunTimeErrorUnknown: 1. */
    static const uint32_t reason[2] = {0x20026u, 0x20023u};
    io_flush();
    (void)semihost(0x18u, (const void *)(uintptr_t)reason[code == 0 ? 0 : 1]);
    for (;;) {
    }
}
