"""Syntax shared by every specification language: the formula AST (`formula`)."""
