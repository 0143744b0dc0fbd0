"""Host-side tools of libuavjam: ctypes binding, plots, benchmarks."""
