"""TLSF input (full format, as SyFCo reads it)."""
