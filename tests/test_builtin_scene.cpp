// Tests of builtin:scene: placeholder, being written.
