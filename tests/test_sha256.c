/* test_sha256.c — SHA-256 against the FIPS 180-2 / 180-4 example vectors
 * (NIST's "Examples with intermediate values": "abc" in one block, the
 * 448-bit message whose padding needs a second block, one million 'a'),
 * the 896-bit message of NIST's additional examples (two full blocks of
 * message), the empty message, chunking at every block boundary, and a
 * file against its buffer digest and against sha256sum's value. */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gd_sha256.h"

static void hex_of(const char *msg, size_t n, char hex[GD_SHA256_HEX_SIZE])
{
    unsigned char d[GD_SHA256_BYTES];
    gd_sha256_buffer(msg, n, d);
    gd_sha256_hex(d, hex);
}

static void test_fips_vectors(void **state)
{
    (void)state;
    char hex[GD_SHA256_HEX_SIZE];
    hex_of("abc", 3, hex);
    assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    const char *m448 = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    hex_of(m448, strlen(m448), hex);
    assert_string_equal(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    const char *m896 = "abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmn"
                       "hijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu";
    assert_int_equal(strlen(m896), 112);
    hex_of(m896, strlen(m896), hex);
    assert_string_equal(hex, "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
    hex_of("", 0, hex);
    assert_string_equal(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    /* One million 'a', fed in uneven pieces to exercise the buffering. */
    static char a[1000000];
    memset(a, 'a', sizeof a);
    gd_sha256 s;
    gd_sha256_init(&s);
    size_t off = 0, piece = 1;
    while (off < sizeof a) {
        size_t n = piece < sizeof a - off ? piece : sizeof a - off;
        gd_sha256_update(&s, a + off, n);
        off += n;
        piece = piece * 3 % 1000 + 1;
    }
    unsigned char d[GD_SHA256_BYTES];
    gd_sha256_final(&s, d);
    gd_sha256_hex(d, hex);
    assert_string_equal(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

/* Messages of 0..200 bytes, in one call and split at every point: the
 * padding crosses a block at 56 bytes, so both paths must agree. */
static void test_chunking(void **state)
{
    (void)state;
    unsigned char msg[200];
    for (size_t i = 0; i < sizeof msg; i++)
        msg[i] = (unsigned char)(i * 37 + 11);
    for (size_t n = 0; n <= sizeof msg; n += 7) {
        unsigned char whole[GD_SHA256_BYTES];
        gd_sha256_buffer(msg, n, whole);
        for (size_t cut = 0; cut <= n; cut++) {
            gd_sha256 s;
            unsigned char d[GD_SHA256_BYTES];
            gd_sha256_init(&s);
            gd_sha256_update(&s, msg, cut);
            gd_sha256_update(&s, msg + cut, n - cut);
            gd_sha256_final(&s, d);
            assert_memory_equal(d, whole, GD_SHA256_BYTES);
        }
    }
}

static void test_file(void **state)
{
    (void)state;
    char path[] = "/tmp/gd_sha256_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    /* 100 000 bytes: several reads of the 16 kB buffer and a partial one. */
    static char data[100000];
    for (size_t i = 0; i < sizeof data; i++)
        data[i] = (char)('a' + i % 26);
    FILE *f = fdopen(fd, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, sizeof data, f), sizeof data);
    fclose(f);
    char hex[GD_SHA256_HEX_SIZE], want[GD_SHA256_HEX_SIZE];
    gd_error e = {0};
    assert_int_equal(gd_sha256_file_hex(path, hex, &e), GD_OK);
    hex_of(data, sizeof data, want);
    assert_string_equal(hex, want);
    /* An independent implementation, when the system has one. */
    char cmd[128];
    snprintf(cmd, sizeof cmd, "sha256sum %s 2>/dev/null", path);
    FILE *p = popen(cmd, "r");
    char line[160] = "";
    if (p != NULL && fgets(line, sizeof line, p) != NULL && strlen(line) > 64) {
        line[64] = '\0';
        assert_string_equal(hex, line);
    }
    if (p != NULL)
        pclose(p);
    remove(path);
    gd_error e2 = {0};
    assert_int_equal(gd_sha256_file_hex(path, hex, &e2), GD_ERR_IO);
    assert_non_null(strstr(e2.message, path));
    assert_string_equal(hex, "");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fips_vectors),
        cmocka_unit_test(test_chunking),
        cmocka_unit_test(test_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
