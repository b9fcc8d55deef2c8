# Prints the tables of codegen/src/exp.rs: 2^(k/128) = SCALE[k] * (1 + TAIL[k]) for k in 0..128,
# SCALE[k] the double nearest 2^(k/128), TAIL[k] the double nearest the relative rest, from
# 300-bit arithmetic (mpmath). Checked independently by codegen/tests/it/exp.rs.
import mpmath

mpmath.mp.prec = 300
scale, tail = [], []
for k in range(128):
    exact = mpmath.mpf(2) ** (mpmath.mpf(k) / 128)
    s = float(exact)  # mpmath rounds to nearest
    scale.append(s)
    tail.append(float((exact - mpmath.mpf(s)) / mpmath.mpf(s)))
ln2_128 = mpmath.log(2) / 128
hi = mpmath.nint(ln2_128 * 2**43) / mpmath.mpf(2) ** 43  # 36 significant bits
print(f"const LN2_BY_128: [f64; 2] = [{float(hi)!r}, {float(ln2_128 - hi)!r}];")
print(f"const BY_LN2_128: f64 = {float(128 / mpmath.log(2))!r};")
for name, values in (("SCALE", scale), ("TAIL", tail)):
    print(f"const {name}: [f64; 128] = [")
    for i in range(0, 128, 4):
        print("    " + ", ".join(repr(v) for v in values[i : i + 4]) + ",")
    print("];")
