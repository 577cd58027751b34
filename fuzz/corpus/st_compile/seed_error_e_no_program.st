// golden: program=Main cycles=1
FUNCTION_BLOCK OnlyAnFb
END_FUNCTION_BLOCK
