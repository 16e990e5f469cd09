"""Property test of the whole API against its own OpenAPI spec (schemathesis):
no generated request, valid or not, may produce a server error."""

import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.checks import not_a_server_error

from service.app import create_app

schema = schemathesis.openapi.from_asgi("/openapi.json", create_app())


@schema.parametrize()
@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck),
          derandomize=True)
def test_no_server_error(case):
    case.call_and_validate(checks=[not_a_server_error])
