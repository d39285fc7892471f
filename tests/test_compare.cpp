// compare tests: being written
