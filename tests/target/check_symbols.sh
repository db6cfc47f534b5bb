#!/usr/bin/env bash
# check_symbols.sh <nm> <elf> <extended-regex of forbidden symbol names>
# Fails, listing them, when any defined or undefined symbol of the ELF matches the pattern exactly.
set -euo pipefail
nm_tool=$1 elf=$2 pattern=$3
[[ -f "$elf" ]] || { echo "check_symbols: no such file: $elf" >&2; exit 2; }
symbols=$("$nm_tool" "$elf" | awk '{print $NF}')
count=$(wc -l <<<"$symbols")
found=$(grep -E "^(${pattern})$" <<<"$symbols" || true)
if [[ -n "$found" ]]; then
  echo "check_symbols: forbidden symbols in $(basename "$elf"):" >&2
  echo "$found" >&2
  exit 1
fi
echo "check_symbols: $(basename "$elf"): none of /${pattern}/ among ${count} symbols"
