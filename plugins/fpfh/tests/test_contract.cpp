// The generic and the Recogniser contract on the `fpfh` plugin.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "contract_traits.hpp"
#include "sortcell/conformance/plugin_contract.hpp"

TEST_CASE_TEMPLATE_INVOKE(sortcell_plugin_contract, localfeatures_contract::Traits);
TEST_CASE_TEMPLATE_INVOKE(sortcell_recogniser_contract, localfeatures_contract::Traits);
