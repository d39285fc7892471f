# pbpr-bench: being written.
