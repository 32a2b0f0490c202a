"""The C1 proof at a boundary or corner vertex (biermann-grundel-zorin2015 Thm 4.2, 4.3, 4.4)."""
