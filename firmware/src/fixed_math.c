/* Fixed-point arithmetic of the fixed-point model path: see hycol/fixed_math.h. */
#include "hycol/fixed_math.h"

/* ------------------------------------------------------------ division */

int64_t hycol_div_round_s64(int64_t num, int64_t den) {
  if (den == 0) return num > 0 ? INT64_MAX : (num < 0 ? INT64_MIN : 0);
  const uint64_t n = hycol_abs_u64(num), d = hycol_abs_u64(den);
  /* n + d / 2 <= 2^63 + 2^62: no uint64 overflow. */
  const uint64_t quotient = (n + d / 2u) / d;
  const int negative = (num < 0) != (den < 0);
  if (negative) return quotient >= (uint64_t)1 << 63 ? INT64_MIN : -(int64_t)quotient;
  return quotient > (uint64_t)INT64_MAX ? INT64_MAX : (int64_t)quotient;
}

/* ------------------------------------------------------ 128-bit integers */

static const uint64_t kLow32 = 0xFFFFFFFFu;

/* a b as 128 bits from four 32 x 32 -> 64 products. */
static hycol_i128 mul_u64(uint64_t a, uint64_t b) {
  const uint64_t a0 = a & kLow32, a1 = a >> 32, b0 = b & kLow32, b1 = b >> 32;
  const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const uint64_t middle = (p00 >> 32) + (p01 & kLow32) + (p10 & kLow32); /* < 3 2^32 */
  hycol_i128 r;
  r.lo = (middle << 32) | (p00 & kLow32);
  r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (middle >> 32);
  return r;
}

static hycol_i128 negate(hycol_i128 a) {
  hycol_i128 r;
  r.lo = ~a.lo + 1u;
  r.hi = ~a.hi + (r.lo == 0u ? 1u : 0u);
  return r;
}

static int is_negative(hycol_i128 a) { return (a.hi >> 63) != 0u; }

hycol_i128 hycol_i128_from_s64(int64_t v) {
  hycol_i128 r;
  r.lo = (uint64_t)v; /* modulo 2^64: the two's-complement bits */
  r.hi = v < 0 ? ~(uint64_t)0 : 0u;
  return r;
}

hycol_i128 hycol_i128_mul_s64(int64_t a, int64_t b) {
  const hycol_i128 magnitude = mul_u64(hycol_abs_u64(a), hycol_abs_u64(b));
  return (a < 0) != (b < 0) ? negate(magnitude) : magnitude;
}

hycol_i128 hycol_i128_add(hycol_i128 a, hycol_i128 b) {
  hycol_i128 r;
  r.lo = a.lo + b.lo;
  r.hi = a.hi + b.hi + (r.lo < a.lo ? 1u : 0u);
  return r;
}

hycol_i128 hycol_i128_sub(hycol_i128 a, hycol_i128 b) { return hycol_i128_add(a, negate(b)); }

int32_t hycol_i128_sign(hycol_i128 a) {
  if (is_negative(a)) return -1;
  return (a.hi | a.lo) != 0u ? 1 : 0;
}

int32_t hycol_i128_compare(hycol_i128 a, hycol_i128 b) { return hycol_i128_sign(hycol_i128_sub(a, b)); }

/* Unsigned a >> shift, shift < 128. */
static hycol_i128 shift_right_u128(hycol_i128 a, uint32_t shift) {
  hycol_i128 r;
  if (shift == 0u) return a;
  if (shift >= 64u) {
    r.lo = a.hi >> (shift - 64u);
    r.hi = 0u;
  } else {
    r.lo = (a.lo >> shift) | (a.hi << (64u - shift));
    r.hi = a.hi >> shift;
  }
  return r;
}

hycol_i128 hycol_i128_shift_right(hycol_i128 a, uint32_t shift) {
  if (shift > 127u) shift = 127u; /* every bit is the sign bit by then */
  if (!is_negative(a)) return shift_right_u128(a, shift);
  /* floor for negative a: ~(~a >> s), ~a being the non-negative -a - 1. */
  hycol_i128 complement;
  complement.hi = ~a.hi;
  complement.lo = ~a.lo;
  const hycol_i128 shifted = shift_right_u128(complement, shift);
  hycol_i128 r;
  r.hi = ~shifted.hi;
  r.lo = ~shifted.lo;
  return r;
}

int64_t hycol_i128_shift_round_sat_s64(hycol_i128 a, uint32_t shift) {
  const int negative = is_negative(a);
  const hycol_i128 magnitude = negative ? negate(a) : a; /* -2^127 stays 2^127 as unsigned */
  uint64_t rounded_hi = 0u, rounded_lo = 0u;
  if (shift < 128u) {
    const hycol_i128 q = shift_right_u128(magnitude, shift);
    const uint64_t half = shift == 0u ? 0u : (shift_right_u128(magnitude, shift - 1u).lo & 1u);
    rounded_lo = q.lo + half;
    rounded_hi = q.hi + (rounded_lo < q.lo ? 1u : 0u);
  }
  if (negative) {
    if (rounded_hi != 0u || rounded_lo > (uint64_t)1 << 63) return INT64_MIN;
    return rounded_lo == (uint64_t)1 << 63 ? INT64_MIN : -(int64_t)rounded_lo;
  }
  if (rounded_hi != 0u || rounded_lo > (uint64_t)INT64_MAX) return INT64_MAX;
  return (int64_t)rounded_lo;
}

/* By halving: 6 steps. */
uint32_t hycol_bit_length_u64(uint64_t x) {
  uint32_t length = 0u;
  for (uint32_t step = 32u; step != 0u; step >>= 1) {
    if ((x >> step) != 0u) {
      x >>= step;
      length += step;
    }
  }
  return length + (uint32_t)x; /* x is now 0 or 1 */
}

hycol_q30_t hycol_ratio01_q30(hycol_i128 num, hycol_i128 den) {
  if (hycol_i128_sign(den) <= 0 || hycol_i128_sign(num) <= 0) return 0;
  if (hycol_i128_compare(num, den) >= 0) return HYCOL_Q30_ONE;
  /* 0 < num < den < 2^127: one shift brings den to [2^32, 2^33), then
   * num 2^30 < 2^63 and the quotient is exact to the final rounding. */
  const uint32_t length = den.hi != 0u ? 64u + hycol_bit_length_u64(den.hi) : hycol_bit_length_u64(den.lo);
  const uint32_t shift = length > 33u ? length - 33u : 0u;
  const uint64_t n = shift_right_u128(num, shift).lo, d = shift_right_u128(den, shift).lo;
  if (d == 0u) return 0; /* unreachable: d >= 2^32 or unshifted den >= 1 */
  const uint64_t q = ((n << 30) + d / 2u) / d;
  return q >= (uint64_t)HYCOL_Q30_ONE ? HYCOL_Q30_ONE : (hycol_q30_t)q;
}

hycol_q30_t hycol_ratio_q30(int64_t num, int64_t den) {
  if (den <= 0) return 0;
  hycol_i128 magnitude;
  magnitude.hi = 0u;
  magnitude.lo = hycol_abs_u64(num); /* <= 2^63: a valid non-negative i128 */
  const hycol_q30_t q = hycol_ratio01_q30(magnitude, hycol_i128_from_s64(den));
  return num < 0 ? -q : q;
}

/* ------------------------------------------------------ roots, vectors */

uint32_t hycol_isqrt_u64(uint64_t x) {
  /* Digit-by-digit (base 4): root and remainder stay exact; 32 steps. */
  uint64_t remainder = x, root = 0u, bit = (uint64_t)1 << 62;
  while (bit > remainder && bit != 0u) bit >>= 2;
  while (bit != 0u) {
    if (remainder >= root + bit) {
      remainder -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  return (uint32_t)root;
}

uint64_t hycol_vec3_normalize_q30(const int64_t v[3], hycol_q30_t unit[3]) {
  uint64_t largest = 0u;
  for (uint32_t k = 0; k < 3u; ++k) {
    const uint64_t m = hycol_abs_u64(v[k]);
    if (m > largest) largest = m;
  }
  if (largest == 0u) {
    for (uint32_t k = 0; k < 3u; ++k) unit[k] = 0;
    return 0u;
  }
  /* Scale so that the largest |component| is in [2^29, 2^30]: exact when
   * scaling up, rounded (relative 2^-30) when scaling down. */
  const uint32_t length = hycol_bit_length_u64(largest);
  int64_t w[3];
  for (uint32_t k = 0; k < 3u; ++k)
    w[k] = length > 30u ? hycol_shift_round_s64(v[k], length - 30u) : v[k] * ((int64_t)1 << (30u - length));
  uint64_t squares = 0u; /* <= 3 2^60 */
  for (uint32_t k = 0; k < 3u; ++k) squares += (uint64_t)(w[k] * w[k]);
  uint64_t root = hycol_isqrt_u64(squares); /* in [2^29, 2^30 sqrt 3] */
  if (squares - root * root > root) ++root;  /* to nearest: (r + 1/2)^2 = r^2 + r + 1/4 */
  if (root == 0u) { /* unreachable (squares >= 2^58): keeps the division guarded */
    for (uint32_t k = 0; k < 3u; ++k) unit[k] = 0;
    return 0u;
  }
  /* One division: 2^61 / root in (2^30, 2^32]; w 2^61 / root < 2^62. */
  const uint64_t reciprocal = (((uint64_t)1 << 61) + root / 2u) / root;
  for (uint32_t k = 0; k < 3u; ++k) {
    const int64_t scaled = hycol_shift_round_s64(w[k] * (int64_t)reciprocal, 31u);
    unit[k] = (hycol_q30_t)hycol_clamp_s64(scaled, -HYCOL_Q30_ONE, HYCOL_Q30_ONE);
  }
  if (length > 30u) {
    const uint32_t up = length - 30u; /* <= 34: root 2^up < 2^65 may saturate */
    return root > (UINT64_MAX >> up) ? UINT64_MAX : root << up;
  }
  const uint32_t down = 30u - length;
  return down == 0u ? root : (root >> down) + ((root >> (down - 1u)) & 1u);
}

/* ------------------------------------------------ elementary functions */

/* Cubic Hermite on one table segment, everything in Q38 (8 bits below the
 * Q30 result): p(u) = y0 + u (c1 + u (c2 + u c3)) with c1 = h m0,
 * c2 = 3 (y1 - y0) - 2 h m0 - h m1, c3 = h m0 + h m1 - 2 (y1 - y0), where
 * y are the node values (Q31 tables), h m the node slopes times the segment
 * width (Q38) and u in [0, 1] (Q30). For both tables |c1| <= 2^32.3,
 * |c2| < 2^25, |c3| < 2^18 (h <= pi/256, |f''| <= 1), so every Horner
 * product is below 2^33 2^30 < 2^63. */
static hycol_q30_t hermite_q30(uint32_t y0_q31, uint32_t y1_q31, int64_t hm0_q38, int64_t hm1_q38, int64_t u_q30) {
  const int64_t y0 = (int64_t)y0_q31 * 128, y1 = (int64_t)y1_q31 * 128; /* Q38, <= 2^38 */
  const int64_t delta = y1 - y0;
  const int64_t c1 = hm0_q38;
  const int64_t c2 = 3 * delta - 2 * hm0_q38 - hm1_q38;
  const int64_t c3 = hm0_q38 + hm1_q38 - 2 * delta;
  int64_t p = c3;
  p = c2 + hycol_shift_round_s64(p * u_q30, 30u);
  p = c1 + hycol_shift_round_s64(p * u_q30, 30u);
  p = hycol_shift_round_s64(p * u_q30, 30u);
  return (hycol_q30_t)hycol_shift_round_s64(y0 + p, 8u);
}

/* sin(k pi / 256) in Q31, k = 0..128 (a quarter wave; sin(pi/2) = 2^31 fits
 * uint32). Generated with mpmath at 50 digits: round(sin(k pi/256) 2^31). */
static const uint32_t kSineQ31[129] = {
    0u, 26352928u, 52701887u, 79042909u, 105372028u, 131685278u,
    157978697u, 184248325u, 210490206u, 236700388u, 262874923u, 289009871u,
    315101295u, 341145265u, 367137861u, 393075166u, 418953276u, 444768294u,
    470516330u, 496193509u, 521795963u, 547319836u, 572761285u, 598116479u,
    623381598u, 648552838u, 673626408u, 698598533u, 723465451u, 748223418u,
    772868706u, 797397602u, 821806413u, 846091463u, 870249095u, 894275671u,
    918167572u, 941921200u, 965532978u, 988999351u, 1012316784u, 1035481766u,
    1058490808u, 1081340445u, 1104027237u, 1126547765u, 1148898640u, 1171076495u,
    1193077991u, 1214899813u, 1236538675u, 1257991320u, 1279254516u, 1300325060u,
    1321199781u, 1341875533u, 1362349204u, 1382617710u, 1402678000u, 1422527051u,
    1442161874u, 1461579514u, 1480777044u, 1499751576u, 1518500250u, 1537020244u,
    1555308768u, 1573363068u, 1591180426u, 1608758157u, 1626093616u, 1643184191u,
    1660027308u, 1676620432u, 1692961062u, 1709046739u, 1724875040u, 1740443581u,
    1755750017u, 1770792044u, 1785567396u, 1800073849u, 1814309216u, 1828271356u,
    1841958164u, 1855367581u, 1868497586u, 1881346202u, 1893911494u, 1906191570u,
    1918184581u, 1929888720u, 1941302225u, 1952423377u, 1963250501u, 1973781967u,
    1984016189u, 1993951625u, 2003586779u, 2012920201u, 2021950484u, 2030676269u,
    2039096241u, 2047209133u, 2055013723u, 2062508835u, 2069693342u, 2076566160u,
    2083126254u, 2089372638u, 2095304370u, 2100920556u, 2106220352u, 2111202959u,
    2115867626u, 2120213651u, 2124240380u, 2127947206u, 2131333572u, 2134398966u,
    2137142927u, 2139565043u, 2141664948u, 2143442326u, 2144896910u, 2146028480u,
    2146836866u, 2147321946u, 2147483648u,
};

/* The segment width pi/256 in Q38, round(pi/256 2^38) < 2^32. */
static const uint64_t kSineStepQ38 = 3373259426u;

/* 2^37 / (2 pi) = kTurnsPerAngleInt + kTurnsPerAngleFrac / 2^32: a Q27
 * angle times it is the angle in Q64 turns, and uint64 arithmetic wraps
 * modulo one turn for free. Error of the constant <= 2^-33, i.e. at most
 * 2^31 2^-33 = 1/4 of a Q64-turn LSB (3.4e-19 rad). */
static const uint64_t kTurnsPerAngleInt = 21874088818u;
static const uint64_t kTurnsPerAngleFrac = 1914743120u;

/* sin(pi/2 f) for f = fraction of a quarter wave in Q62, f in [0, 2^62]. */
static hycol_q30_t quarter_sine(uint64_t f) {
  uint32_t index = (uint32_t)(f >> 55); /* 128 segments: the top 7 of 62 bits */
  int64_t u = (int64_t)((f >> 25) & (uint64_t)(HYCOL_Q30_ONE - 1)); /* next 30 bits: Q30 in the segment */
  if (index >= 128u) { /* f == 2^62: the last node */
    index = 127u;
    u = HYCOL_Q30_ONE;
  }
  /* Node slope: h cos(x_k) = h sin(pi/2 - x_k), from the same table. */
  const int64_t hm0 = (int64_t)((kSineStepQ38 * kSineQ31[128u - index] + ((uint64_t)1 << 30)) >> 31);
  const int64_t hm1 = (int64_t)((kSineStepQ38 * kSineQ31[127u - index] + ((uint64_t)1 << 30)) >> 31);
  return hermite_q30(kSineQ31[index], kSineQ31[index + 1u], hm0, hm1, u);
}

void hycol_sincos_q30(hycol_q27_t angle, hycol_q30_t* sine, hycol_q30_t* cosine) {
  /* Phase in Q64 turns: (angle K_int + floor(angle K_frac / 2^32)) mod 2^64. */
  const int64_t low = (int64_t)angle * (int64_t)kTurnsPerAngleFrac; /* |.| < 2^63 */
  const int64_t low_floor =
      low >= 0 ? (int64_t)((uint64_t)low >> 32) : -(int64_t)((hycol_abs_u64(low) + kLow32) >> 32);
  const uint64_t phase = (uint64_t)(int64_t)angle * kTurnsPerAngleInt + (uint64_t)low_floor;
  const uint32_t quadrant = (uint32_t)(phase >> 62);
  const uint64_t f = phase & (((uint64_t)1 << 62) - 1u);
  const hycol_q30_t s = quarter_sine(f);                       /* sin of the angle within the quadrant */
  const hycol_q30_t c = quarter_sine(((uint64_t)1 << 62) - f); /* its cos */
  hycol_q30_t rs, rc;
  switch (quadrant) {
    case 0u: rs = s; rc = c; break;
    case 1u: rs = c; rc = -s; break;
    case 2u: rs = -s; rc = -c; break;
    default: rs = -c; rc = s; break;
  }
  if (sine != 0) *sine = rs;
  if (cosine != 0) *cosine = rc;
}

/* tanh(k / 64) in Q31, k = 0..768 ([0, 12]; 1 - tanh 12 = 7.6e-11 rounds
 * to 2^31). Generated with mpmath at 50 digits: round(tanh(k/64) 2^31). */
static const uint32_t kTanhQ31[769] = {
    0u, 33551702u, 67087027u, 100589633u, 134043238u, 167431658u,
    200738834u, 233948866u, 267046038u, 300014853u, 332840059u, 365506674u,
    398000016u, 430305726u, 462409793u, 494298576u, 525958823u, 557377695u,
    588542781u, 619442116u, 650064194u, 680397984u, 710432940u, 740159012u,
    769566653u, 798646828u, 827391017u, 855791222u, 883839965u, 911530290u,
    938855767u, 965810482u, 992389039u, 1018586552u, 1044398644u, 1069821434u,
    1094851532u, 1119486029u, 1143722488u, 1167558933u, 1190993835u, 1214026103u,
    1236655069u, 1258880475u, 1280702458u, 1302121540u, 1323138607u, 1343754898u,
    1363971989u, 1383791779u, 1403216471u, 1422248561u, 1440890820u, 1459146280u,
    1477018219u, 1494510142u, 1511625774u, 1528369038u, 1544744046u, 1560755080u,
    1576406585u, 1591703148u, 1606649491u, 1621250457u, 1635510996u, 1649436155u,
    1663031067u, 1676300937u, 1689251036u, 1701886689u, 1714213263u, 1726236161u,
    1737960815u, 1749392670u, 1760537185u, 1771399821u, 1781986033u, 1792301266u,
    1802350947u, 1812140482u, 1821675246u, 1830960580u, 1840001788u, 1848804130u,
    1857372819u, 1865713017u, 1873829831u, 1881728313u, 1889413451u, 1896890171u,
    1904163334u, 1911237734u, 1918118093u, 1924809064u, 1931315227u, 1937641087u,
    1943791074u, 1949769543u, 1955580771u, 1961228961u, 1966718233u, 1972052634u,
    1977236130u, 1982272611u, 1987165888u, 1991919693u, 1996537682u, 2001023435u,
    2005380453u, 2009612162u, 2013721914u, 2017712985u, 2021588576u, 2025351816u,
    2029005763u, 2032553402u, 2035997648u, 2039341346u, 2042587275u, 2045738144u,
    2048796596u, 2051765210u, 2054646501u, 2057442919u, 2060156855u, 2062790638u,
    2065346536u, 2067826760u, 2070233464u, 2072568746u, 2074834649u, 2077033160u,
    2079166216u, 2081235701u, 2083243450u, 2085191248u, 2087080830u, 2088913886u,
    2090692061u, 2092416952u, 2094090114u, 2095713059u, 2097287257u, 2098814137u,
    2100295089u, 2101731462u, 2103124571u, 2104475690u, 2105786059u, 2107056884u,
    2108289334u, 2109484547u, 2110643629u, 2111767651u, 2112857658u, 2113914661u,
    2114939645u, 2115933563u, 2116897344u, 2117831889u, 2118738072u, 2119616742u,
    2120468724u, 2121294818u, 2122095801u, 2122872427u, 2123625428u, 2124355516u,
    2125063379u, 2125749687u, 2126415091u, 2127060220u, 2127685686u, 2128292084u,
    2128879988u, 2129449960u, 2130002540u, 2130538255u, 2131057616u, 2131561118u,
    2132049242u, 2132522455u, 2132981208u, 2133425941u, 2133857079u, 2134275035u,
    2134680210u, 2135072992u, 2135453758u, 2135822874u, 2136180694u, 2136527563u,
    2136863812u, 2137189767u, 2137505741u, 2137812038u, 2138108952u, 2138396771u,
    2138675772u, 2138946223u, 2139208386u, 2139462513u, 2139708851u, 2139947636u,
    2140179101u, 2140403468u, 2140620954u, 2140831770u, 2141036119u, 2141234200u,
    2141426204u, 2141612318u, 2141792720u, 2141967587u, 2142137087u, 2142301385u,
    2142460640u, 2142615006u, 2142764634u, 2142909668u, 2143050249u, 2143186514u,
    2143318595u, 2143446620u, 2143570713u, 2143690995u, 2143807583u, 2143920590u,
    2144030125u, 2144136296u, 2144239206u, 2144338953u, 2144435637u, 2144529350u,
    2144620183u, 2144708226u, 2144793563u, 2144876278u, 2144956451u, 2145034161u,
    2145109482u, 2145182488u, 2145253251u, 2145321838u, 2145388318u, 2145452754u,
    2145515209u, 2145575745u, 2145634419u, 2145691290u, 2145746413u, 2145799841u,
    2145851627u, 2145901820u, 2145950471u, 2145997625u, 2146043330u, 2146087630u,
    2146130567u, 2146172184u, 2146212522u, 2146251619u, 2146289514u, 2146326244u,
    2146361844u, 2146396350u, 2146429794u, 2146462210u, 2146493629u, 2146524082u,
    2146553598u, 2146582207u, 2146609936u, 2146636812u, 2146662861u, 2146688109u,
    2146712581u, 2146736300u, 2146759290u, 2146781572u, 2146803170u, 2146824103u,
    2146844392u, 2146864057u, 2146883117u, 2146901591u, 2146919496u, 2146936851u,
    2146953672u, 2146969976u, 2146985778u, 2147001094u, 2147015939u, 2147030328u,
    2147044273u, 2147057790u, 2147070891u, 2147083589u, 2147095897u, 2147107825u,
    2147119387u, 2147130594u, 2147141455u, 2147151982u, 2147162186u, 2147172076u,
    2147181661u, 2147190951u, 2147199956u, 2147208684u, 2147217143u, 2147225342u,
    2147233289u, 2147240991u, 2147248457u, 2147255692u, 2147262705u, 2147269503u,
    2147276091u, 2147282477u, 2147288666u, 2147294664u, 2147300479u, 2147306114u,
    2147311576u, 2147316870u, 2147322001u, 2147326974u, 2147331794u, 2147336466u,
    2147340994u, 2147345383u, 2147349637u, 2147353760u, 2147357756u, 2147361629u,
    2147365383u, 2147369022u, 2147372548u, 2147375966u, 2147379279u, 2147382490u,
    2147385602u, 2147388619u, 2147391543u, 2147394376u, 2147397123u, 2147399785u,
    2147402365u, 2147404866u, 2147407290u, 2147409639u, 2147411916u, 2147414123u,
    2147416262u, 2147418335u, 2147420345u, 2147422292u, 2147424180u, 2147426009u,
    2147427783u, 2147429502u, 2147431167u, 2147432782u, 2147434347u, 2147435864u,
    2147437334u, 2147438759u, 2147440140u, 2147441479u, 2147442776u, 2147444033u,
    2147445252u, 2147446434u, 2147447579u, 2147448688u, 2147449764u, 2147450806u,
    2147451817u, 2147452796u, 2147453745u, 2147454665u, 2147455557u, 2147456421u,
    2147457259u, 2147458071u, 2147458858u, 2147459621u, 2147460360u, 2147461076u,
    2147461771u, 2147462444u, 2147463096u, 2147463728u, 2147464341u, 2147464935u,
    2147465511u, 2147466069u, 2147466610u, 2147467134u, 2147467642u, 2147468135u,
    2147468612u, 2147469075u, 2147469523u, 2147469958u, 2147470379u, 2147470787u,
    2147471183u, 2147471566u, 2147471938u, 2147472298u, 2147472647u, 2147472986u,
    2147473314u, 2147473632u, 2147473940u, 2147474239u, 2147474528u, 2147474809u,
    2147475081u, 2147475344u, 2147475600u, 2147475847u, 2147476087u, 2147476320u,
    2147476545u, 2147476764u, 2147476976u, 2147477181u, 2147477380u, 2147477573u,
    2147477760u, 2147477941u, 2147478117u, 2147478287u, 2147478452u, 2147478612u,
    2147478766u, 2147478917u, 2147479062u, 2147479203u, 2147479340u, 2147479473u,
    2147479601u, 2147479726u, 2147479846u, 2147479963u, 2147480077u, 2147480186u,
    2147480293u, 2147480396u, 2147480496u, 2147480593u, 2147480687u, 2147480778u,
    2147480867u, 2147480952u, 2147481035u, 2147481116u, 2147481193u, 2147481269u,
    2147481342u, 2147481413u, 2147481482u, 2147481548u, 2147481613u, 2147481676u,
    2147481736u, 2147481795u, 2147481852u, 2147481907u, 2147481961u, 2147482013u,
    2147482063u, 2147482112u, 2147482159u, 2147482205u, 2147482249u, 2147482292u,
    2147482334u, 2147482375u, 2147482414u, 2147482452u, 2147482489u, 2147482524u,
    2147482559u, 2147482592u, 2147482625u, 2147482656u, 2147482687u, 2147482716u,
    2147482745u, 2147482773u, 2147482800u, 2147482826u, 2147482851u, 2147482876u,
    2147482899u, 2147482922u, 2147482945u, 2147482966u, 2147482987u, 2147483008u,
    2147483027u, 2147483046u, 2147483065u, 2147483083u, 2147483100u, 2147483117u,
    2147483133u, 2147483149u, 2147483165u, 2147483180u, 2147483194u, 2147483208u,
    2147483221u, 2147483235u, 2147483247u, 2147483260u, 2147483272u, 2147483283u,
    2147483294u, 2147483305u, 2147483316u, 2147483326u, 2147483336u, 2147483346u,
    2147483355u, 2147483364u, 2147483373u, 2147483381u, 2147483389u, 2147483397u,
    2147483405u, 2147483412u, 2147483420u, 2147483427u, 2147483434u, 2147483440u,
    2147483447u, 2147483453u, 2147483459u, 2147483465u, 2147483470u, 2147483476u,
    2147483481u, 2147483486u, 2147483491u, 2147483496u, 2147483501u, 2147483505u,
    2147483510u, 2147483514u, 2147483518u, 2147483522u, 2147483526u, 2147483530u,
    2147483533u, 2147483537u, 2147483540u, 2147483543u, 2147483547u, 2147483550u,
    2147483553u, 2147483556u, 2147483559u, 2147483561u, 2147483564u, 2147483567u,
    2147483569u, 2147483572u, 2147483574u, 2147483576u, 2147483578u, 2147483581u,
    2147483583u, 2147483585u, 2147483587u, 2147483588u, 2147483590u, 2147483592u,
    2147483594u, 2147483595u, 2147483597u, 2147483599u, 2147483600u, 2147483602u,
    2147483603u, 2147483604u, 2147483606u, 2147483607u, 2147483608u, 2147483610u,
    2147483611u, 2147483612u, 2147483613u, 2147483614u, 2147483615u, 2147483616u,
    2147483617u, 2147483618u, 2147483619u, 2147483620u, 2147483621u, 2147483622u,
    2147483622u, 2147483623u, 2147483624u, 2147483625u, 2147483625u, 2147483626u,
    2147483627u, 2147483627u, 2147483628u, 2147483629u, 2147483629u, 2147483630u,
    2147483630u, 2147483631u, 2147483631u, 2147483632u, 2147483632u, 2147483633u,
    2147483633u, 2147483634u, 2147483634u, 2147483635u, 2147483635u, 2147483636u,
    2147483636u, 2147483636u, 2147483637u, 2147483637u, 2147483637u, 2147483638u,
    2147483638u, 2147483638u, 2147483639u, 2147483639u, 2147483639u, 2147483639u,
    2147483640u, 2147483640u, 2147483640u, 2147483640u, 2147483641u, 2147483641u,
    2147483641u, 2147483641u, 2147483642u, 2147483642u, 2147483642u, 2147483642u,
    2147483642u, 2147483642u, 2147483643u, 2147483643u, 2147483643u, 2147483643u,
    2147483643u, 2147483643u, 2147483644u, 2147483644u, 2147483644u, 2147483644u,
    2147483644u, 2147483644u, 2147483644u, 2147483644u, 2147483645u, 2147483645u,
    2147483645u, 2147483645u, 2147483645u, 2147483645u, 2147483645u, 2147483645u,
    2147483645u, 2147483645u, 2147483645u, 2147483646u, 2147483646u, 2147483646u,
    2147483646u, 2147483646u, 2147483646u, 2147483646u, 2147483646u, 2147483646u,
    2147483646u, 2147483646u, 2147483646u, 2147483646u, 2147483646u, 2147483646u,
    2147483646u, 2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u,
    2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u,
    2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u,
    2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u,
    2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u,
    2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u, 2147483647u,
    2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u,
    2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u,
    2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u,
    2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u,
    2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u,
    2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u, 2147483648u,
    2147483648u,
};

/* h (1 - y^2) in Q38 for h = 2^-6 and y a Q31 node value. */
static int64_t tanh_step_slope_q38(uint32_t y_q31) {
  const uint64_t square = (uint64_t)y_q31 * y_q31; /* Q62, <= 2^62 */
  const uint64_t one_minus = ((uint64_t)1 << 62) - square;
  return (int64_t)((one_minus + ((uint64_t)1 << 29)) >> 30); /* Q62 -> Q32, times 2^-6 -> Q38 */
}

#define TANH_TABLE_END ((int32_t)12 << 27) /* Q27 */

hycol_q30_t hycol_tanh_q30(hycol_q27_t x) {
  if (x >= TANH_TABLE_END) return HYCOL_Q30_ONE;
  if (x <= -TANH_TABLE_END) return -HYCOL_Q30_ONE;
  const uint32_t magnitude = (uint32_t)(x < 0 ? -x : x); /* < 12 2^27 */
  const uint32_t index = magnitude >> 21;                 /* segments of 2^-6: 2^21 Q27 LSBs */
  const int64_t u = (int64_t)(magnitude & 0x1FFFFFu) * 512; /* Q21 in the segment -> Q30 */
  const hycol_q30_t t = hermite_q30(kTanhQ31[index], kTanhQ31[index + 1u], tanh_step_slope_q38(kTanhQ31[index]),
                                    tanh_step_slope_q38(kTanhQ31[index + 1u]), u);
  return x < 0 ? -t : t;
}
