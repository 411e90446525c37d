"""Bundled robots of tampkit (installed as a package so a wheel carries it)."""
