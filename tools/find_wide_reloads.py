#!/usr/bin/env python3
"""Lists loads that read back, wider, what a few instructions before was stored narrower.

    tools/find_wide_reloads.py BINARY [FUNCTION_REGEX]
    tools/find_wide_reloads.py build/prof/vela 'vela::(Context|runtime|codec::grid|simd::Kernels)'

A load is forwarded from an older store still in the store buffer only if the store covers
it; a load wider than the stores it overlaps waits until they have reached the cache (a
dozen cycles or more). Compilers make such pairs when they build a small struct in pieces
and copy it whole: a temporary returned by value and assigned, a lambda's captures passed by
value. In vela, removing such pairs made velocity-chained seeks 7-11 % faster (bench/HISTORY.md,
"Stores read back wider than they were written").

The scan is a heuristic over `objdump -d` (AT&T syntax): within one straight run of code (a
jump, call or return ends it), a store to disp(%reg) followed within 40 instructions by a load
from disp'(%reg), the register unchanged in between, whose bytes overlap the store's without
lying inside them. It sees neither stores and loads through different registers nor pairs
across branches; what it prints is worth reading in `perf annotate`, not proof of a stall.
"""
import re
import subprocess
import sys

WINDOW = 40
VECTOR_MOVES = ("vmovdqa64", "vmovdqu64", "vmovdqa32", "vmovdqu32", "vmovups", "vmovaps", "vmovupd",
                "vmovapd", "vmovdqu", "vmovdqa", "movdqa", "movdqu", "movups", "movaps", "movupd", "movapd")
MEMORY = re.compile(r"(-?0x[0-9a-f]+|)\((%[a-z0-9]+)\)")  # disp(%base), no index register
OPERANDS = re.compile(r",(?![^(]*\))")  # commas outside parentheses


def register_bytes(name):
    r = name.strip().lstrip("%")
    if re.fullmatch(r"r\d+d", r) or re.fullmatch(r"e[a-z]{2}", r):
        return 4
    if re.fullmatch(r"r\d+w", r) or r in ("ax", "bx", "cx", "dx", "si", "di", "bp", "sp"):
        return 2
    if re.fullmatch(r"r\d+b", r) or r in ("al", "bl", "cl", "dl", "ah", "bh", "ch", "dh", "sil", "dil"):
        return 1
    if re.fullmatch(r"r\d+|r[a-z]{2}", r):
        return 8
    return None


def access_bytes(mnemonic, operands, register_operand):
    if mnemonic.startswith(VECTOR_MOVES):
        return 64 if "%zmm" in operands else 32 if "%ymm" in operands else 16
    sizes = {"movq": 8, "vmovq": 8, "movsd": 8, "vmovsd": 8, "movd": 4, "vmovd": 4, "movss": 4,
             "vmovss": 4, "movl": 4, "movw": 2, "movb": 1}
    if mnemonic in sizes:
        return sizes[mnemonic]
    if mnemonic.startswith(("movzb", "movsb")):
        return 1
    if mnemonic.startswith(("movzw", "movsw")):
        return 2
    if mnemonic == "mov":
        return register_bytes(register_operand)
    return None


def memory_access(mnemonic, operands):
    """('store' | 'load', displacement, base, bytes) for a plain move to or from disp(%base)."""
    if not mnemonic.startswith(("mov", "vmov")):
        return None
    parts = [p.strip() for p in OPERANDS.split(operands)]
    if len(parts) != 2:
        return None
    source, destination = parts
    to_memory, from_memory = MEMORY.fullmatch(destination), MEMORY.fullmatch(source)
    if to_memory and not from_memory and not source.startswith("$"):
        size = access_bytes(mnemonic, operands, source)
        return ("store", int(to_memory.group(1) or "0", 16), to_memory.group(2), size) if size else None
    if from_memory and not to_memory:
        size = access_bytes(mnemonic, operands, destination)
        return ("load", int(from_memory.group(1) or "0", 16), from_memory.group(2), size) if size else None
    return None


def scan(name, instructions):
    stores = []  # (index, displacement, base, bytes, address)
    for i, (address, mnemonic, operands) in enumerate(instructions):
        if mnemonic.startswith(("j", "call", "ret")):
            stores = []
            continue
        access = memory_access(mnemonic, operands)
        if access and access[0] == "store":
            stores.append((i, access[1], access[2], access[3], address))
        elif access:
            _, displacement, base, size = access
            for (j, s_displacement, s_base, s_size, s_address) in stores:
                overlaps = s_displacement < displacement + size and displacement < s_displacement + s_size
                inside = s_displacement <= displacement and displacement + size <= s_displacement + s_size
                if s_base == base and i - j <= WINDOW and overlaps and not inside:
                    yield (f"{name}\n    store {s_address}: {s_size} bytes at {s_displacement}({base}), "
                           f"load {address}: {size} bytes at {displacement}({base})")
                    break
        written = [p.strip() for p in OPERANDS.split(operands)][-1] if operands else ""
        if written.startswith("%"):  # a register written: stores through it no longer pair
            stores = [s for s in stores if s[2] != written]


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__.split("\n\n")[1])
    pattern = re.compile(sys.argv[2]) if len(sys.argv) == 3 else None
    listing = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-C", sys.argv[1]],
                             capture_output=True, text=True, check=True).stdout
    name, instructions, found = None, [], 0

    def flush():
        nonlocal found
        if name is not None and (pattern is None or pattern.search(name)):
            for report in scan(name, instructions):
                print(report)
                found += 1

    for line in listing.splitlines():
        header = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if header:
            flush()
            name, instructions = header.group(1), []
            continue
        instruction = re.match(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if instruction and name is not None:
            instructions.append(instruction.groups())
    flush()
    print(f"{found} pair(s)", file=sys.stderr)


if __name__ == "__main__":
    main()
