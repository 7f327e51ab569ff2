# What every module shares: the counter-based random streams (random_stream.h), numbers as
# text (number_text.h) and constants. Depends on the standard library only.
deltabench_module(common
  SOURCES
    number_text.cc)
