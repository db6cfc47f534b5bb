#!/usr/bin/env python3
"""dbcgen: generates a header-only C++17 codec from a DBC file.

    python3 dbcgen.py --namespace mu::can --output out/mu_ecu_dbc.hpp in.dbc

Errors are printed as `<file>:<line>: error: <reason>` and exit with status 1.
"""

from __future__ import annotations

import argparse
import os
import sys

from cpp_emitter import emit_header
from cpp_names import check_names, check_namespace
from dbc_errors import DbcError
from dbc_lexer import decode_dbc_bytes
from dbc_parser import parse_dbc
from dbc_references import resolve_references
from layout_checks import check_layout, check_unique_ids_and_names


def generate(dbc_bytes: bytes, namespace: str, source_name: str) -> str:
    namespace_parts = check_namespace(namespace)
    parsed = parse_dbc(decode_dbc_bytes(dbc_bytes))
    check_unique_ids_and_names(parsed.database)
    database = resolve_references(parsed)
    check_layout(database)
    check_names(database, namespace_parts)
    return emit_header(database, namespace, source_name)


def _write_header(path: str, text: str) -> None:
    data = text.encode("utf-8")
    directory = os.path.dirname(path)
    if directory:
        os.makedirs(directory, exist_ok=True)
    with open(path, "wb") as handle:
        handle.write(data)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description="Generate a C++17 codec header from a DBC file.")
    parser.add_argument("--namespace", required=True, help="C++ namespace of the generated code, e.g. mu::can")
    parser.add_argument("--output", required=True, help="header file to write")
    parser.add_argument("dbc", help="input DBC file")
    args = parser.parse_args(argv)
    try:
        with open(args.dbc, "rb") as handle:
            dbc_bytes = handle.read()
    except OSError as error:
        print(f"{args.dbc}:0: error: cannot read the file: {error.strerror}", file=sys.stderr)
        return 1
    try:
        header = generate(dbc_bytes, args.namespace, os.path.basename(args.dbc))
    except DbcError as error:
        print(error.format(args.dbc), file=sys.stderr)
        return 1
    _write_header(args.output, header)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
