# The C example against the ftc static library. From the repository root:
#   make -C examples/c          # cargo build -p ftc-ffi, then compile paper_fault_loop
#   make -C examples/c run      # closes the paper-fault loop, CSV on stdout
#   make -C examples/c clock    # the controller's clock statuses (0, 6, 7, 8, 9, 10), checked
# PROFILE=release uses target/release (cargo build --release -p ftc-ffi).

ROOT    := ../..
PROFILE ?= debug
CARGO_FLAGS := $(if $(filter release,$(PROFILE)),--release,)
LIB     := $(ROOT)/target/$(PROFILE)/libftc_ffi.a
CC      ?= cc
CFLAGS  ?= -std=c99 -O2 -Wall -Wextra
LDLIBS  := -lpthread -ldl -lm

paper_fault_loop: paper_fault_loop.c $(ROOT)/include/ftc.h lib
	@$(CC) $(CFLAGS) -I$(ROOT)/include paper_fault_loop.c $(LIB) $(LDLIBS) -o $@

clock_statuses: clock_statuses.c $(ROOT)/include/ftc.h lib
	@$(CC) $(CFLAGS) -I$(ROOT)/include clock_statuses.c $(LIB) $(LDLIBS) -o $@

clock: clock_statuses
	@cd $(ROOT) && examples/c/clock_statuses < scenarios/paper-fault.toml

lib:
	@cd $(ROOT) && cargo build -p ftc-ffi $(CARGO_FLAGS)

run: paper_fault_loop
	@cd $(ROOT) && examples/c/paper_fault_loop scenarios/paper-fault.toml

clean:
	rm -f paper_fault_loop clock_statuses

.PHONY: lib run clock clean
