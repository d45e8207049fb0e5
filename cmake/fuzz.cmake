# libFuzzer harness for the core (issue 7).
