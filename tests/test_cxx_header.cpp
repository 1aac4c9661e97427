// The public headers compile as C++ and describe the same layouts there as in C.
#include "nacre/nacre.h"

#include <cstdio>

extern "C" size_t nacre_c_sizes(int which);

int main()
{
    const size_t cxx[] = {sizeof(nacre_material), sizeof(nacre_layer), sizeof(nacre_mesh), sizeof(nacre_vertex),
                          sizeof(nacre_stats), sizeof(nacre_frame_desc), sizeof(nacre_renderer_desc),
                          sizeof(nacre_error), sizeof(nacre_image_diff)};
    int passed = 0, failed = 0;
    for (int i = 0; i < (int)(sizeof cxx / sizeof cxx[0]); ++i) {
        if (cxx[i] == nacre_c_sizes(i)) passed++;
        else {
            failed++;
            std::fprintf(stderr, "layout %d: C++ %zu, C %zu\n", i, cxx[i], nacre_c_sizes(i));
        }
    }
    std::printf("cxx_header: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
