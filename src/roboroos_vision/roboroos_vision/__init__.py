"""Region-growing overhead-camera tracker of robots and ball (paper section 2.2)."""
