// A tiny program outside the project: reads a session file through the installed libsketch.
#include <sketch/client.h>
#include <sketch/client.hpp>
#include <sketch/session.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const sketch::Session s = sketch::read_session_file(argv[1]);
    std::size_t samples = 0;
    for (const auto& st : s.strokes) samples += st.samples.size();
    std::printf("%zu strokes, %zu samples; client %s\n", s.strokes.size(), samples, sketch_client_version());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
