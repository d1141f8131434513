// Minimal Cortex-M start-up: the vector table, and a reset handler that copies
// .data from flash, clears .bss, runs the static constructors and calls main.
// Every other exception stops at a breakpoint (the emulator reports it; a
// debugger shows where).
#include <stdint.h>

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[], __stack_top[];
extern void (*__init_array_start[])(void), (*__init_array_end[])(void);
int main(void);
void reset_handler(void);

// Where main returns to: the emulator stops here (firmware/mcu/run_elf.py).
__attribute__((noinline, used)) void scanshade_halt(void) {
  for (;;) __asm__ volatile("bkpt #0");
}
static void fault_handler(void) {
  for (;;) __asm__ volatile("bkpt #1");
}

// The initial stack pointer, then the reset handler and the 14 other
// ARMv6-M/ARMv7-M system exceptions (no peripheral interrupts are used).
struct vector_table {
  uint32_t* initial_sp;
  void (*handler[15])(void);
};
__attribute__((section(".vectors"), used)) const struct vector_table vectors = {
    __stack_top,
    {reset_handler, fault_handler, fault_handler, fault_handler, fault_handler, fault_handler, 0, 0, 0, 0,
     fault_handler, fault_handler, 0, fault_handler, fault_handler},
};

void reset_handler(void) {
  for (uint32_t *s = __data_load, *d = __data_start; d < __data_end;) *d++ = *s++;
  for (uint32_t* d = __bss_start; d < __bss_end;) *d++ = 0;
  for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) (*f)();
  main();
  scanshade_halt();
}
