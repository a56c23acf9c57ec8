"""Message catalogues, one module per language; every module has the same keys (tests/ui/test_i18n.py checks)."""
