# The same program through pkg-config (static libraries: --static):
#   make -C examples/downstream PKG_CONFIG_PATH=PREFIX/lib/pkgconfig
CC ?= cc
PKG_CONFIG ?= pkg-config

peak_force: peak_force.c
	$(CC) -std=c17 -Wall -Wextra -o $@ $< $$($(PKG_CONFIG) --cflags --libs --static scissor_xval)

clean:
	rm -f peak_force

.PHONY: clean
