#!/usr/bin/env python3
"""Tests of toolchain/analysis/stack_usage.py and footprint.py on small fixtures built here with the cross compiler.

  run_analysis_tests.py CASE --work DIR --cxx arm-none-eabi-g++ --cpu-flags "-mcpu=..." --tools DIR
                        [--objdump P] [--nm P] [--size P]

fixtures/chain.S has hand-written frames; its worst case (436 bytes) is worked out in its header comment.
fixtures/recursion.S holds graphs without a bound; fixtures/jump_table.S a switch's jump table. fixtures/chain.cpp checks the C++ name matching against the
compiler's .su/.ci files. The footprint cases compare with arm-none-eabi-size.
"""

import argparse
import json
import os
import re
import shlex
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURES = os.path.join(HERE, "fixtures")
LD = os.path.join(FIXTURES, "fixture.ld")
CXXFLAGS = ["-std=c++17", "-Os", "-ffunction-sections", "-fdata-sections", "-fstack-usage", "-fno-exceptions",
            "-fno-rtti", "-fno-threadsafe-statics"]

failures = []


def check(condition, message):
    if condition:
        print(f"ok    {message}")
    else:
        print(f"FAIL  {message}")
        failures.append(message)


def equal(actual, expected, what):
    check(actual == expected, f"{what}: {actual!r} == {expected!r}")


class Env:
    def __init__(self, args):
        self.args = args
        self.cpu = shlex.split(args.cpu_flags)
        self.work = os.path.join(os.path.abspath(args.work), args.case)
        shutil.rmtree(self.work, ignore_errors=True)
        os.makedirs(os.path.join(self.work, "obj"))

    def sh(self, cmd, expect_rc=0, cwd=None):
        print("+ " + " ".join(shlex.quote(c) for c in cmd))
        proc = subprocess.run(cmd, cwd=cwd or self.work, capture_output=True, text=True)
        sys.stdout.write(proc.stdout)
        sys.stdout.write(proc.stderr)
        self.last_output = proc.stdout + proc.stderr
        if expect_rc is not None and proc.returncode != expect_rc:
            raise SystemExit(f"FAIL  exit status {proc.returncode}, expected {expect_rc}: {' '.join(cmd)}")
        return proc

    def build_asm(self, name, source, link_flags=()):
        obj = os.path.join("obj", name + ".S.obj")
        self.sh([self.args.cxx] + self.cpu + ["-c", os.path.join(FIXTURES, source), "-o", obj])
        elf = name + ".elf"
        self.sh([self.args.cxx] + self.cpu + ["-nostdlib", "-T", LD, "-Wl,-Map=" + elf + ".map", obj, "-o", elf]
                + list(link_flags))
        return os.path.join(self.work, elf)

    def build_cpp(self, name, callgraph_info):
        obj = os.path.join("obj", "chain.cpp.obj")
        flags = CXXFLAGS + (["-fcallgraph-info=su"] if callgraph_info else [])
        self.sh([self.args.cxx] + self.cpu + flags + ["-c", os.path.join(FIXTURES, "chain.cpp"), "-o", obj])
        elf = name + ".elf"
        self.sh([self.args.cxx] + self.cpu + ["--specs=nano.specs", "-nostartfiles", "-Wl,--gc-sections", "-T", LD,
                                              "-Wl,-Map=" + elf + ".map", obj, "-o", elf])
        return os.path.join(self.work, elf)

    def stack(self, elf, *extra, expect_rc=0, tag="stack"):
        out = os.path.join(self.work, f"{tag}.json")
        self.sh([sys.executable, os.path.join(self.args.tools, "stack_usage.py"), elf, "--build-dir", self.work,
                 "--objdump", self.args.objdump, "--json", out] + list(extra), expect_rc=expect_rc)
        with open(out, encoding="utf-8") as handle:
            return json.load(handle)

    def footprint(self, elf, *extra, expect_rc=0, tag="footprint"):
        out = os.path.join(self.work, f"{tag}.json")
        self.sh([sys.executable, os.path.join(self.args.tools, "footprint.py"), elf, "--objdump", self.args.objdump,
                 "--nm", self.args.nm, "--json", out] + list(extra), expect_rc=expect_rc)
        with open(out, encoding="utf-8") as handle:
            return json.load(handle)


def frames(result):
    return {f["function"]: f["frame"] for f in result["functions"]}


# --- chain.S: hand-worked numbers -------------------------------------------------------------------------------

def chain_checks(r):
    got = frames(r)
    for name, frame in CHAIN_FRAMES.items():
        equal(got.get(name), frame, f"frame of {name} (from the disassembly)")
    equal([row["function"] for row in r["main"]["chain"]], ["Reset_Handler", "main", "func_a", "func_b"],
          "deepest main chain")
    equal([row["cumulative"] for row in r["main"]["chain"]], [8, 32, 96, 224], "cumulative depths")
    equal(r["main"]["depth"], 224, "main chain depth")
    equal({i["function"]: i["depth"] for i in r["isrs"]},
          {"TIMER0_IRQHandler": 104, "SysTick_Handler": 32, "Default_Handler": 0},
          "ISR depths (vector table; SysTick falls through into systick_body)")
    equal(sorted(r["address_taken"]), ["cb_big", "cb_lit", "cb_movw", "cb_small"],
          "function pointers: .rodata table, .data pointer, literal pool, movw/movt")
    equal(sorted((s["function"], s["class"]) for s in r["indirect_sites"]),
          [("TIMER0_IRQHandler", "plain"), ("main", "exact"), ("main", "exact"), ("main", "plain")],
          "indirect call sites: constant addresses are exact calls, loads through a table are plain")
    equal(r["exception_frame"], 108, "exception frame with FP context")
    equal([row["function"] for row in r["isr_chain"]], ["(exception entry)", "TIMER0_IRQHandler", "cb_big"],
          "ISR chain through the indirect call")
    equal(r["total"], 436, "worst case 224 + 108 + 104")
    equal(r["errors"], [], "no errors")
    b = next(f for f in r["functions"] if f["function"] == "func_b")
    equal(b["tail_calls"], ["func_c"], "func_b tail-calls func_c")


CHAIN_FRAMES = {"Reset_Handler": 8, "main": 24, "func_a": 64, "func_b": 128, "func_c": 40, "shallow": 4,
                "cb_small": 8, "cb_big": 96, "cb_lit": 0, "cb_movw": 16, "SysTick_Handler": 0, "systick_body": 32,
                "TIMER0_IRQHandler": 8, "Default_Handler": 0}


def case_stack_chain(env):
    elf = env.build_asm("chain", "chain.S")
    r = env.stack(elf)
    equal(r["address_info"], "scan of data words", "function pointers found by scanning data")
    chain_checks(r)
    elf = env.build_asm("chain_relocs", "chain.S", ["-Wl,--emit-relocs"])
    r = env.stack(elf, tag="relocs")
    equal(r["address_info"], "relocations (--emit-relocs)", "function pointers found from the relocations")
    chain_checks(r)


def case_stack_jump_table(env):
    elf = env.build_asm("jump_table", "jump_table.S", ["-Wl,--emit-relocs"])
    r = env.stack(elf)
    equal(r["indirect_sites"], [], "a jump table is not an indirect call")
    equal([row["function"] for row in r["main"]["chain"]], ["Reset_Handler", "dispatch", "leaf"], "main chain")
    equal(r["main"]["depth"], 32, "main chain depth 8 + 8 + 16")
    equal(r["total"], 68, "worst case 32 + 36")
    equal(r["errors"], [], "no errors")


def case_stack_options(env):
    elf = env.build_asm("chain", "chain.S")
    equal(env.stack(elf, "--isr-nesting", "all", tag="nest")["total"], 224 + (108 + 104) + (108 + 32) + (108 + 0),
          "--isr-nesting all: every distinct ISR nested, each with its exception frame")
    equal(env.stack(elf, "--exception-frame", "0", tag="noexc")["total"], 224 + 104, "--exception-frame 0")
    r = env.stack(elf, "--indirect", "TIMER0_IRQHandler=cb_small", tag="ind")
    equal({i["function"]: i["depth"] for i in r["isrs"]}["TIMER0_IRQHandler"], 16, "--indirect narrows the targets")
    equal(r["total"], 224 + 108 + 32, "worst ISR is then SysTick_Handler")
    r = env.stack(elf, "--entry", "func_a", "--isr", "SysTick_Handler", tag="entry")
    equal((r["main"]["depth"], r["total"]), (192, 192 + 108 + 32), "--entry/--isr replace the vector table")
    r = env.stack(elf, "--frame", "func_c=500", tag="frame")
    equal(r["main"]["depth"], 8 + 24 + 64 + 500, "--frame override; tail-called func_c now the deepest")
    equal(r["main"]["chain"][-1]["via"], "tail call", "chain shows the tail call")


def case_stack_limit(env):
    elf = env.build_asm("chain", "chain.S")
    r = env.stack(elf, "--limit", "436", tag="at")
    equal(r["ok"], True, "--limit 436: ok, exit 0")
    r = env.stack(elf, "--limit", "435", expect_rc=1, tag="below")
    equal(r["ok"], False, "--limit 435: exceeded, exit 1")


def case_stack_recursion(env):
    elf = env.build_asm("recursion", "recursion.S")
    r = env.stack(elf, expect_rc=2)
    text = "\n".join(r["errors"])
    check("recursion: rec_a -> rec_b -> rec_a" in text, "mutual recursion reported")
    check("recursion: ind_self -(indirect)-> ind_self" in text, "recursion through the indirect-call rule reported")
    check("unbounded dynamic stack in dyn_alloca" in text, "sub sp, rN reported as unbounded")
    check(not any("loop_" in e for e in r["errors"]), "a loop of tail calls is not recursion")
    check(any("loop of tail calls" in w for w in r["warnings"]), "... but is mentioned")
    r = env.stack(elf, "--entry", "ind_entry", "--indirect", "ind_self=", tag="ind")
    equal((r["main"]["depth"], r["errors"]), (24, []), "--indirect ind_self= resolves it")
    r = env.stack(elf, "--entry", "dyn_entry", "--frame", "dyn_alloca=64", tag="dyn")
    equal((r["main"]["depth"], r["errors"]), (72, []), "--frame bounds the dynamic frame")
    r = env.stack(elf, "--entry", "loop_a", tag="loop")
    equal((r["main"]["depth"], r["errors"]), (8, []), "tail-call loop depth")


# --- chain.cpp: compiler frames ----------------------------------------------------------------------------------

SU_NAMES = {"Reset_Handler": "void Reset_Handler()", "_ZN2fx3runEi": "int fx::run(int)",
            "_ZN2fx6level1ILi24EEEii": "int fx::level1(int) [with int N = 24]",
            "_ZN12_GLOBAL__N_13mixEPVKii": "int {anonymous}::mix(const volatile int*, int)",
            "_ZN2fx5scaleEi": "int fx::scale(int)", "_ZN2fx5scaleEf": "int fx::scale(float)",
            "_ZN2fx4Loud3putEi": "virtual int fx::Loud::put(int)", "_ZN2fx5Heavy6crunchEi": "virtual int fx::Heavy::crunch(int)",
            "Default_Handler": "void Default_Handler()"}


def read_su(path):
    table = {}
    with open(path, encoding="utf-8") as handle:
        for line in handle:
            name, size, qualifier = line.rstrip("\n").split("\t")
            table[name.split(":", 3)[3]] = int(size)
    return table


def cpp_case(env, callgraph_info):
    elf = env.build_cpp("chain_cpp", callgraph_info)
    su = read_su(os.path.join(env.work, "obj", "chain.cpp.su"))
    if callgraph_info:
        check(os.path.exists(os.path.join(env.work, "obj", "chain.cpp.ci")), "-fcallgraph-info=su wrote chain.cpp.ci")
    r = env.stack(elf)
    fn = {f["function"]: f for f in r["functions"]}
    expected = {mangled: su[name] for mangled, name in SU_NAMES.items()}
    source = "ci" if callgraph_info else "su"
    if not callgraph_info:
        # .su names carry no mangling: the overloads fx::scale(int)/(float) are one key, the larger frame wins.
        expected["_ZN2fx5scaleEi"] = expected["_ZN2fx5scaleEf"] = max(expected["_ZN2fx5scaleEi"],
                                                                       expected["_ZN2fx5scaleEf"])
    for mangled, frame in expected.items():
        equal((fn.get(mangled, {}).get("frame"), fn.get(mangled, {}).get("source")), (frame, source),
              f"frame of {SU_NAMES[mangled]} from .{source}")
        check(fn[mangled]["disasm_frame"] <= frame, f"disassembly estimate of {mangled} within the compiler's")
    memset = fn.get("memset")
    check(memset is not None and memset["source"] == "cfi" and memset["frame"] == memset["disasm_frame"],
          "memset (newlib) framed from its DWARF CFI, which agrees with the disassembly")
    equal(r["address_taken"], [], "no plain function pointers")
    equal(r["vtable_slots"], {"0": ["fx::Heavy::crunch(int)", "fx::Loud::put(int)"]}, "both overriders in vtable slot 0")
    sites = {tuple(s["names"] or ()): s for s in r["indirect_sites"]}
    equal(sorted((s["function"], s["class"], s["slot"]) for s in r["indirect_sites"]),
          [("Default_Handler", "virtual", 0), ("fx::run(int)", "virtual", 0)], "two virtual calls through slot 0")
    f = {k: v["frame"] for k, v in fn.items()}
    mix = f["_ZN12_GLOBAL__N_13mixEPVKii"]
    put_chain = f["_ZN2fx4Loud3putEi"] + f["_ZN2fx5scaleEf"] + mix
    crunch_chain = f["_ZN2fx5Heavy6crunchEi"]
    if callgraph_info:
        # The .ci call locations name the method on each call's line: put() and crunch() are told apart.
        equal(sorted(sites), [("crunch",), ("put",)], "method names from the call's source line")
        equal(sites[("put",)]["targets"], ["fx::Loud::put(int)"], "g_sink->put() reaches Loud::put only")
        equal(sites[("crunch",)]["targets"], ["fx::Heavy::crunch(int)"], "g_deep->crunch() reaches Heavy::crunch only")
        run_indirect, isr_indirect = put_chain, crunch_chain
    else:
        # By the slot alone, each call may reach either overrider.
        run_indirect = isr_indirect = max(put_chain, crunch_chain)
    run_callees = max(f["_ZN2fx6level1ILi24EEEii"] + mix, f["_ZN2fx5scaleEi"] + mix, run_indirect, memset["frame"])
    main_depth = f["Reset_Handler"] + f["_ZN2fx3runEi"] + run_callees
    equal(r["main"]["depth"], main_depth, "main chain worked out from the compiler's frames")
    expected_chain = (["Reset_Handler", "_ZN2fx3runEi", "_ZN2fx4Loud3putEi", "_ZN2fx5scaleEf"] if callgraph_info
                      else ["Reset_Handler", "_ZN2fx3runEi", "_ZN2fx5Heavy6crunchEi"])
    equal([row["function"] for row in r["main"]["chain"]][:len(expected_chain)], expected_chain,
          "deepest chain via the vtable")
    equal(r["main"]["chain"][2]["via"], "indirect call", "... through the indirect call")
    isr_depth = f["Default_Handler"] + isr_indirect
    equal(r["isrs"][0]["depth"], isr_depth, "Default_Handler chain")
    equal(r["total"], main_depth + r["exception_frame"] + isr_depth, "total")
    equal(r["exception_frame"], 108, "FP code (float conversions): exception frame with FP context")
    equal(r["errors"], [], "no errors")


def case_stack_cpp_su(env):
    cpp_case(env, callgraph_info=False)


def case_stack_cpp_ci(env):
    cpp_case(env, callgraph_info=True)


# --- footprint -------------------------------------------------------------------------------------------------

def size_sections(env, elf):
    out = env.sh([env.args.size, "-A", elf]).stdout
    sizes = {}
    for line in out.splitlines():
        m = re.match(r"^(\.\S+)\s+(\d+)\s+(\d+)", line)
        if m:
            sizes[m.group(1)] = int(m.group(2))
    berkeley = env.sh([env.args.size, "-B", elf]).stdout.splitlines()[1].split()
    return sizes, int(berkeley[0]), int(berkeley[1]), int(berkeley[2])


def case_footprint_fixture(env):
    elf = env.build_asm("chain", "chain.S", ["-Wl,--print-memory-usage"])
    ld_usage = {name: int(used) for name, used in re.findall(r"^\s*(\w+):\s+(\d+) B", env.last_output, re.M)}
    sizes, text, data, bss = size_sections(env, elf)
    r = env.footprint(elf)
    flash = sum(sizes.get(s, 0) for s in (".isr_vector", ".text", ".rodata", ".ARM.exidx", ".data"))
    equal(r["flash"], flash, "flash = .isr_vector + .text + .rodata + .ARM.exidx + .data (size -A)")
    equal(r["flash"], text + data, "flash = text + data (size -B)")
    equal((r["data"], r["bss"], r["static_ram"]), (12, 256, 268), "static RAM: .data 12 + .bss 256 (fixture)")
    equal(r["reserved"], [{"section": "._stack", "size": 2048, "kind": "stack"}], "stack reservation")
    equal(bss, r["bss"] + 2048, "size -B bss = .bss + ._stack")
    equal((r["top_symbols"][0]["name"], r["top_symbols"][0]["size"]), ("big_buffer", 256), "largest symbol")
    regions = {g["name"]: g["used"] for g in r["regions"]}
    equal(regions, ld_usage, "region use = ld --print-memory-usage")
    equal(regions["RAM"], 272 + 2048, "RAM region: .data 12 + .bss 256 + 4 B of ALIGN(8) + stack 2048")
    equal(r["flash_extent"], ld_usage["FLASH"], "flash extent (alignment gaps included) = ld's FLASH use")
    gap = sizes[".rodata"] and ((sizes[".text"] + 3) & ~3) - sizes[".text"]
    equal(r["flash_extent"], flash + gap, "flash extent = sum + the gap aligning .rodata to 4")
    text_row = next(s for s in r["sections"] if s["section"] == ".text")
    equal(text_row["content"].get("code"), sizes[".text"] - text_row["content"].get("fill", 0), ".text breakdown")


def case_footprint_limits(env):
    elf = env.build_asm("chain", "chain.S")
    stack = env.stack(elf)
    stack_json = os.path.join(env.work, "stack.json")
    flash = env.footprint(elf, tag="plain")["flash_extent"]
    r = env.footprint(elf, "--stack-json", stack_json, "--flash-limit", str(flash), "--ram-limit", "704", tag="at")
    equal((r["stack"], r["ram_total"], r["ok"]), (436, 268 + 436, True), "RAM = static + worst-case stack, at limits")
    r = env.footprint(elf, "--stack-json", stack_json, "--flash-limit", str(flash - 1), tag="flash", expect_rc=1)
    equal([c["id"] for c in r["checks"] if not c["ok"]], ["flash"], "flash limit exceeded -> exit 1")
    r = env.footprint(elf, "--stack-json", stack_json, "--ram-limit", "703", tag="ram", expect_rc=1)
    equal([c["id"] for c in r["checks"] if not c["ok"]], ["ram"], "RAM limit exceeded -> exit 1")
    big = os.path.join(env.work, "big_stack.json")
    with open(big, "w", encoding="utf-8") as handle:
        json.dump(dict(stack, total=4096), handle)
    r = env.footprint(elf, "--stack-json", big, "--ram-limit", "16384", tag="reserve", expect_rc=1)
    equal([c["id"] for c in r["checks"] if not c["ok"]], ["stack_reservation"],
          "worst-case stack larger than the 2048-byte reservation -> exit 1")
    bad = os.path.join(env.work, "bad_stack.json")
    with open(bad, "w", encoding="utf-8") as handle:
        json.dump(dict(stack, errors=["recursion: a -> a"]), handle)
    r = env.footprint(elf, "--stack-json", bad, "--ram-limit", "16384", tag="bad", expect_rc=1)
    equal([c["id"] for c in r["checks"] if not c["ok"]], ["stack_analysis"], "stack analysis errors fail the check")


CASES = {name[len("case_"):]: fn for name, fn in globals().items() if name.startswith("case_")}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case", choices=sorted(CASES))
    parser.add_argument("--work", required=True)
    parser.add_argument("--cxx", required=True)
    parser.add_argument("--cpu-flags", required=True)
    parser.add_argument("--tools", required=True)
    parser.add_argument("--objdump", default="arm-none-eabi-objdump")
    parser.add_argument("--nm", default="arm-none-eabi-nm")
    parser.add_argument("--size", default="arm-none-eabi-size")
    args = parser.parse_args()
    CASES[args.case](Env(args))
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
