// turntable: being written
