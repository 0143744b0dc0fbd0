"""Training side of libuavjam: the world binding, Gymnasium environments, metrics.

Physics, features and decisions live in C/C++ (libuavjam, libujworld); this
package only drives them (one source of truth for every model and decision).
"""
