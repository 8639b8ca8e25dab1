/* Core primitives with known answers: Philox and SHA-256 test vectors.
 * Links the core library alone, which also proves the core needs neither
 * libyaml, HDF5 nor SQLite. */
#include "core/fastmath.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "t.h"
#include <string.h>

int main(void)
{
    /* Random123's known-answer vectors for philox4x32-10 */
    struct {
        uint32_t c[4], k[2], out[4];
    } kat[] = {
        {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
        {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff},
         {0xffffffff, 0xffffffff},
         {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
        {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344},
         {0xa4093822, 0x299f31d0},
         {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}},
    };
    for (int i = 0; i < 3; i++) {
        cl_rng4 r = cl_philox_raw(kat[i].c, kat[i].k);
        for (int w = 0; w < 4; w++)
            CHECK(r.v[w] == kat[i].out[w], "philox vector %d word %d: %08x", i, w, r.v[w]);
    }
    /* distinct purposes and ids give distinct streams */
    cl_rng4 a = cl_philox(1, 5, 7, CL_RNG_NOISE), b = cl_philox(1, 5, 7, CL_RNG_GROWTH_RATE),
            c = cl_philox(1, 6, 7, CL_RNG_NOISE);
    CHECK(memcmp(&a, &b, sizeof a) != 0 && memcmp(&a, &c, sizeof a) != 0, "streams collide");
    /* uniform mean and variance over many draws */
    double s = 0, s2 = 0;
    int n = 200000;
    for (int i = 0; i < n; i++) {
        double u =
            cl_u01_53(cl_philox(3, (uint64_t)i, 0, 1).v[0], cl_philox(3, (uint64_t)i, 0, 1).v[1]);
        s += u;
        s2 += u * u;
    }
    CHECK_NEAR(s / n, 0.5, 4 * sqrt(1.0 / 12 / n), "uniform mean");
    CHECK_NEAR(s2 / n - (s / n) * (s / n), 1.0 / 12, 0.002, "uniform variance");

    /* the noise's sine and cosine of a turn match libm */
    double worst = 0;
    for (int i = 0; i <= 100000; i++) {
        double u = i / 100001.0, sn, cs;
        cl_sincos_turn(u, &sn, &cs);
        worst = fmax(worst, fmax(fabs(sn - sin(2 * M_PI * u)), fabs(cs - cos(2 * M_PI * u))));
    }
    CHECK(worst < 1e-13, "sincos_turn error %g", worst);

    const char *msgs[] = {"abc", "", "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"};
    const char *want[] = {"ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad",
                          "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855",
                          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"};
    for (int i = 0; i < 3; i++) {
        cl_sha256 h;
        unsigned char d[32];
        char hex[65];
        cl_sha256_init(&h);
        cl_sha256_update(&h, msgs[i], strlen(msgs[i]));
        cl_sha256_final(&h, d);
        cl_sha256_hex(d, hex);
        CHECK(strcmp(hex, want[i]) == 0, "sha256 vector %d: %s", i, hex);
    }
    /* a million 'a's, fed in uneven pieces */
    {
        cl_sha256 h;
        unsigned char d[32];
        char hex[65], buf[997];
        memset(buf, 'a', sizeof buf);
        cl_sha256_init(&h);
        size_t left = 1000000;
        while (left) {
            size_t k = left < sizeof buf ? left : sizeof buf;
            cl_sha256_update(&h, buf, k);
            left -= k;
        }
        cl_sha256_final(&h, d);
        cl_sha256_hex(d, hex);
        CHECK(strcmp(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0") == 0,
              "sha256 million a: %s", hex);
    }
    return T_DONE();
}
