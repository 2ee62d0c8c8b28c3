# Bad configuration and arguments (docs/operations.md): each service refuses them before touching the bus.
mrac_add_test(bad_config_test SOURCES bad_config_test.cpp
  DEPS mrac_test_support LABELS fault TIMEOUT 300 RUN_SERIAL)


# Input that crashed, hung or lied : NaN/inf options, too few joints,
# config files that are directories, FIFOs or hold complex or duplicate keys.
mrac_add_test(bad_input_test SOURCES bad_input_test.cpp
  DEPS mrac_test_support LABELS fault TIMEOUT 600 RUN_SERIAL)

# One CLI convention (docs/operations.md, "Every executable"): --version, one --rate range, old
# option spellings, --log-file; every executable.
mrac_add_test(cli_convention_test SOURCES cli_convention_test.cpp
  DEPS mrac_test_support LABELS integration tools TIMEOUT 300)

# The exit-code table (docs/operations.md, services/common exit_codes.hpp) for every executable:
# an unknown option, a missing or refused configuration file, a --root without deploy/, --help.
mrac_add_test(exit_code_test SOURCES exit_code_test.cpp
  DEPS mrac_test_support mrac_service LABELS integration tools TIMEOUT 300)
