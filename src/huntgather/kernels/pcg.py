"""numpy's default generator, compiled: SeedSequence seeding, PCG64 and Generator.random.

`default_rng(seed)` seeds a PCG64 from SeedSequence(seed).generate_state(4, uint64); each
double of `Generator.random()` is the top 53 bits of the next 64-bit output over 2**53. These
kernels do the same, word for word (numpy keeps both streams stable across versions), so a
compiled placer can draw as it goes, seed by seed, and leave a generator where numpy's would be.
A generator is four uint64 words: the 128-bit state and increment, high word first.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from huntgather.kernels.jit import helper, inlined, kernel

U64 = np.uint64
M32 = U64(0xFFFFFFFF)
S32 = U64(32)
#: SeedSequence's hash constants (numpy.random.bit_generator).
INIT_A, MULT_A = U64(0x43B0D7E5), U64(0x931E8875)
INIT_B, MULT_B = U64(0x8B51F9DD), U64(0x58F38DED)
MIX_L, MIX_R, XSHIFT = U64(0xCA01F9DD), U64(0x4973F715), U64(16)
#: PCG64's 128-bit multiplier, high and low words.
MUL_HI, MUL_LO = U64(0x2360ED051FC65DA4), U64(0x4385DF649FCCF645)
#: 2**-53: a 53-bit integer to a double in [0, 1).
TO_UNIT = 1.0 / 9007199254740992.0


@inlined
def hashmix(value: np.uint64, const: np.uint64) -> tuple[np.uint64, np.uint64]:
    """SeedSequence's hashmix on 32-bit words: the hashed value and the next constant."""
    value = value ^ const
    const = (const * MULT_A) & M32
    value = (value * const) & M32
    return value ^ (value >> XSHIFT), const


@inlined
def mix(x: np.uint64, y: np.uint64) -> np.uint64:
    """SeedSequence's mix of two 32-bit words."""
    result = (MIX_L * x - MIX_R * y) & M32
    return result ^ (result >> XSHIFT)


@intrinsic
def mulhi(typingctx: Any, a: Any, b: Any) -> Any:
    """The high 64 bits of the 128-bit product a * b of two uint64: one widening multiply.

    numba has no 128-bit integers; this is LLVM's, which x86 does in one instruction.
    """
    if a != types.uint64 or b != types.uint64:
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        wide = ir.IntType(128)
        product = builder.mul(builder.zext(args[0], wide), builder.zext(args[1], wide))
        return builder.trunc(builder.lshr(product, ir.Constant(wide, 64)), ir.IntType(64))

    return types.uint64(types.uint64, types.uint64), codegen


@inlined
def step(gen: np.ndarray) -> None:
    """Advance a PCG64 state (gen: state high, low, increment high, low) by one LCG step."""
    s_hi, s_lo = gen[0], gen[1]
    # Compiled code calls an intrinsic without its typing context, which numba passes.
    hi = mulhi(s_lo, MUL_LO) + s_lo * MUL_HI + s_hi * MUL_LO  # type: ignore[call-arg]
    lo = s_lo * MUL_LO
    new_lo = lo + gen[3]
    gen[0] = hi + gen[2] + U64(new_lo < lo)
    gen[1] = new_lo


@helper
def next_double(gen: np.ndarray) -> float:
    """The next double of Generator.random() from PCG64 state gen, advanced in place."""
    step(gen)
    hi, lo = gen[0], gen[1]
    value, rot = hi ^ lo, hi >> U64(58)
    out = (value >> rot) | (value << ((U64(64) - rot) & U64(63)))
    return float(out >> U64(11)) * TO_UNIT


@helper
def seed_generator(seed: np.uint64, gen: np.ndarray, work: np.ndarray) -> None:
    """Set gen to the PCG64 state of numpy.random.default_rng(seed), for 0 <= seed < 2**64.

    work: scratch for 12 words (SeedSequence's pool of 4, then the 8 words it generates).
    """
    high = seed >> S32
    const = INIT_A
    for i in range(4):
        word = seed & M32 if i == 0 else (high if i == 1 else U64(0))
        work[i], const = hashmix(word, const)
    for i_src in range(4):
        for i_dst in range(4):
            if i_src != i_dst:
                hashed, const = hashmix(work[i_src], const)
                work[i_dst] = mix(work[i_dst], hashed)
    const = INIT_B
    for i in range(8):
        value = work[i % 4] ^ const
        const = (const * MULT_B) & M32
        value = (value * const) & M32
        work[4 + i] = value ^ (value >> XSHIFT)
    # generate_state(4, uint64) pairs the words little end first: seed high, low, inc high, low.
    seed_hi, seed_lo = work[4] | (work[5] << S32), work[6] | (work[7] << S32)
    inc_hi, inc_lo = work[8] | (work[9] << S32), work[10] | (work[11] << S32)
    # pcg_setseq_128_srandom_r: inc = (initseq << 1) | 1; step; state += initstate; step.
    gen[0], gen[1] = U64(0), U64(0)
    gen[2] = (inc_hi << U64(1)) | (inc_lo >> U64(63))
    gen[3] = (inc_lo << U64(1)) | U64(1)
    step(gen)
    lo = gen[1] + seed_lo
    gen[0] = gen[0] + seed_hi + U64(lo < gen[1])
    gen[1] = lo
    step(gen)


@kernel
def seed_generators(seeds: np.ndarray, gens: np.ndarray) -> None:
    """gens[b] := the PCG64 state of default_rng(seeds[b]); seeds (B,) uint64, gens (B, 4)."""
    work = np.empty(12, dtype=np.uint64)
    for b in range(seeds.shape[0]):
        seed_generator(seeds[b], gens[b], work)


@kernel
def doubles(gen: np.ndarray, n: int) -> np.ndarray:
    """The next n doubles of Generator.random() from PCG64 state gen (4,), advanced."""
    out = np.empty(n)
    for i in range(n):
        out[i] = next_double(gen)
    return out
