"""`text/csv` request bodies next to JSON on the same operation.

A route that accepts CSV is declared with ``route_class_override=csv_route(body)``
(``body`` a :class:`CsvBody`) and ``openapi_extra=body.openapi()``. The spec then lists
both media types under the operation's ``requestBody.content`` (the JSON schema as
FastAPI derives it, and ``text/csv`` as a string) and the query parameters that carry,
for a CSV body, what a JSON body carries in its fields.

A CSV request is read by the operation's ``translate`` into the fields of the JSON body
(a dict), which then passes the very same request model validation, so a CSV and a JSON
request of the same data get the same answer and the same 422s. A bad CSV is a 422
naming the column (and the line) through :class:`optim.InvalidInputError`. Query
parameters sent with a JSON body are refused (422 naming the parameter), so none is
silently ignored.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from fastapi import Request, Response
from fastapi.routing import APIRoute
from pydantic import BaseModel
from starlette.concurrency import run_in_threadpool

import optim

__all__ = ["CSV_MEDIA_TYPE", "CsvParam", "CsvBody", "csv_route", "is_csv", "param_from_model"]

#: The media type of a CSV body (a ``charset`` parameter, UTF-8 only, is allowed).
CSV_MEDIA_TYPE = "text/csv"


@dataclass(frozen=True)
class CsvParam:
    """A query parameter of a CSV request.

    Attributes
    ----------
    name : str
        Parameter name.
    schema : dict
        Its JSON schema (``type`` number, integer, boolean, string or array of strings,
        comma-separated in the query), without a ``default`` (generated clients would send
        it with JSON bodies, where query parameters are refused).
    description : str
        What it is, with its unit.
    """

    name: str
    schema: dict[str, Any]
    description: str

    def convert(self, raw: str) -> Any:
        """The value of ``raw`` as its schema's type, or a 422 naming the parameter."""
        kind = self.schema.get("type")
        try:
            if kind == "number":
                return float(raw)
            if kind == "integer":
                return int(raw)
        except ValueError:
            raise optim.InvalidInputError(
                f"{self.name}: expected a {kind}, got {raw!r}", field=self.name
            ) from None
        if kind == "boolean":
            if raw.lower() not in ("true", "false", "1", "0"):
                raise optim.InvalidInputError(
                    f"{self.name}: expected true or false, got {raw!r}", field=self.name
                )
            return raw.lower() in ("true", "1")
        if kind == "array":
            return [s.strip() for s in raw.split(",") if s.strip()]
        return raw


def _inline(schema: dict[str, Any], defs: Mapping[str, Any]) -> dict[str, Any]:
    """``schema`` with ``$ref``s into ``defs`` replaced by their targets."""
    if "$ref" in schema:
        return _inline(dict(defs[schema["$ref"].rsplit("/", 1)[-1]]), defs)
    out: dict[str, Any] = {}
    for k, v in schema.items():
        if isinstance(v, dict):
            out[k] = _inline(v, defs)
        elif isinstance(v, list):
            out[k] = [_inline(i, defs) if isinstance(i, dict) else i for i in v]
        else:
            out[k] = v
    return out


def param_from_model(model: type[BaseModel], name: str, note: str = "") -> CsvParam:
    """A query parameter with the schema and description of ``model``'s field ``name``."""
    full = model.model_json_schema()
    prop = _inline(full["properties"][name], full.get("$defs", {}))
    description = prop.pop("description", "")
    prop.pop("title", None)
    # No `default` in the spec: a generated client would send it with every JSON body too.
    if "default" in prop:
        note = f"{note} Default {json.dumps(prop.pop('default'))}.".strip()
    return CsvParam(name, prop, f"{description} {note}".strip())


Translate = Callable[[bytes, dict[str, Any]], dict[str, Any]]


@dataclass(frozen=True)
class CsvBody:
    """How an operation reads a ``text/csv`` body.

    Attributes
    ----------
    description : str
        The CSV format (columns, units), for the spec.
    params : tuple of CsvParam
        Query parameters of a CSV request.
    translate : callable
        ``translate(body_bytes, params)`` -> the fields of the JSON body; ``params`` holds
        the query parameters given, converted to their types.
    example : str
        A short CSV body for the spec.
    """

    description: str
    params: tuple[CsvParam, ...]
    translate: Translate
    example: str

    def openapi(self) -> dict[str, Any]:
        """The ``openapi_extra`` of the operation: the CSV media type and parameters."""
        return {
            "requestBody": {
                "content": {
                    CSV_MEDIA_TYPE: {
                        "schema": {"type": "string", "description": self.description},
                        "example": self.example,
                    }
                }
            },
            "parameters": [
                {
                    "name": p.name,
                    "in": "query",
                    "required": False,
                    "schema": p.schema,
                    "description": f"text/csv bodies only: {p.description}",
                }
                for p in self.params
            ],
        }

    def query(self, request: Request) -> dict[str, Any]:
        """The query parameters, converted; an unknown or repeated one is a 422."""
        known = {p.name: p for p in self.params}
        out: dict[str, Any] = {}
        for name, raw in request.query_params.multi_items():
            if name not in known:
                raise optim.InvalidInputError(
                    f"{name}: expected a query parameter among {', '.join(known)}, got {name!r}",
                    field=name,
                )
            if name in out:
                raise optim.InvalidInputError(f"{name}: expected once, got twice", field=name)
            out[name] = known[name].convert(raw)
        return out


def is_csv(request: Request) -> bool:
    """Whether the request's Content-Type is ``text/csv`` (any parameters)."""
    value = request.headers.get("content-type", "")
    return value.split(";", 1)[0].strip().lower() == CSV_MEDIA_TYPE


class ParsedCsvRequest(Request):
    """A CSV request whose body FastAPI reads as the JSON fields it became."""

    def __init__(self, scope: Any, receive: Any, raw: bytes, fields: dict[str, Any]) -> None:
        super().__init__(scope, receive)
        self.raw = raw or b"{}"
        self.fields = fields

    async def body(self) -> bytes:
        """The CSV bytes as sent (never empty, so FastAPI reads :meth:`json`)."""
        return self.raw

    async def json(self) -> Any:
        """The JSON body's fields read from the CSV."""
        return self.fields


def csv_route(body: CsvBody) -> type[APIRoute]:
    """A route class reading ``text/csv`` bodies with ``body``, JSON ones as usual."""

    class CsvRoute(APIRoute):
        def get_route_handler(self) -> Callable[[Request], Any]:
            handler = super().get_route_handler()

            async def route(request: Request) -> Response:
                if not is_csv(request):
                    if request.query_params:
                        name = next(iter(request.query_params))
                        raise optim.InvalidInputError(
                            f"{name}: expected query parameters with a text/csv body only; "
                            "put the field in the JSON body",
                            field=name,
                        )
                    return await handler(request)
                params = body.query(request)
                raw = await request.body()
                fields = await run_in_threadpool(body.translate, raw, params)
                headers = [(k, v) for k, v in request.scope["headers"] if k != b"content-type"]
                scope = {
                    **request.scope,
                    "headers": [*headers, (b"content-type", b"application/json")],
                }
                return await handler(ParsedCsvRequest(scope, request.receive, raw, fields))

            return route

    return CsvRoute
