// builtin:scene: placeholder, being written.
