#include "core/plugin_loader.h"

#include <dlfcn.h>
#include <link.h>
#include <signal.h>
#include <ucontext.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/hash.h"
#include "core/plugin_api.h"

namespace formica {

namespace fs = std::filesystem;

namespace {

constexpr const char* kEntrySymbol = "formica_plugin_entry";

// No plug-in is this large: a file beyond it is refused before it is read.
constexpr std::uintmax_t kLibraryMaxBytes = std::uintmax_t{1} << 30;

// Refuses what is no plug-in library before reading it: absent, not a regular file, larger
// than any library (kLibraryMaxBytes), unreadable, or not starting with the ELF magic.
void CheckLibraryFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ConfigError(path, "", "plug-in not found: no such file");
  if (!fs::is_regular_file(path, ec)) throw ConfigError(path, "", "plug-in is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kLibraryMaxBytes) {
    throw ConfigError(path, "", "plug-in is " + std::to_string(size) + " bytes, more than any shared library formica loads (" +
                                    std::to_string(kLibraryMaxBytes) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", std::string("cannot read the plug-in: ") + std::strerror(errno));
  char magic[4] = {};
  in.read(magic, 4);
  if (in.gcount() != 4 || std::string_view(magic, 4) != "\x7f" "ELF") {
    throw ConfigError(path, "", "not a loadable shared library: not an ELF file");
  }
}

// The library's content hash: FNV-1a of its bytes, read in 1 MiB pieces once the file
// passed CheckLibraryFile.
std::uint64_t HashLibrary(const std::string& path) {
  CheckLibraryFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", std::string("cannot read the plug-in: ") + std::strerror(errno));
  std::vector<char> buf(std::size_t{1} << 20);
  std::uint64_t h = Fnv1a(std::string_view());
  while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
    h = Fnv1a(std::string_view(buf.data(), static_cast<std::size_t>(in.gcount())), h);
  }
  if (in.bad()) throw ConfigError(path, "", std::string("cannot read the plug-in: ") + std::strerror(errno));
  return h;
}

// The entry point, or a ConfigError saying why there is none.
const PluginEntry& OpenEntry(const std::string& path, const std::string& canonical) {
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw ConfigError(path, "", std::string("not a loadable shared library: ") + (why ? why : "dlopen failed"));
  }
  // Never dlclosed: the registry keeps objects whose code lives in the library.
  dlerror();
  void* symbol = dlsym(handle, kEntrySymbol);
  if (symbol == nullptr) {
    throw ConfigError(path, "", std::string("no entry point ") + kEntrySymbol +
                                    " (a plug-in puts FORMICA_PLUGIN(name, register_function) from "
                                    "core/plugin_api.h in one of its .cc files)");
  }
  using EntryFn = const PluginEntry* (*)();
  const PluginEntry* entry = reinterpret_cast<EntryFn>(symbol)();
  if (entry == nullptr) throw ConfigError(path, "", std::string(kEntrySymbol) + " returned no entry");
  if (entry->api_version != kPluginApiVersion) {
    throw ConfigError(path, "", "built against plug-in API version " + std::to_string(entry->api_version) +
                                    ", this formica has version " + std::to_string(kPluginApiVersion) +
                                    " (rebuild the plug-in against this formica)");
  }
  if (entry->register_plugin == nullptr) throw ConfigError(path, "", "the entry point has no registration function");
  return *entry;
}

// --- the crash report (async-signal-safe: fixed buffers, write(2), raise) ---
constexpr std::size_t kCrashTextMax = 8192;
char g_crash_paths[kCrashTextMax];  // the loaded paths, ", "-separated, NUL-terminated
volatile sig_atomic_t g_crash_paths_ready = 0;

// Where each loaded plug-in's machine code lies (its executable PT_LOAD segments), so that
// a fault is blamed on the plug-in whose instruction faulted, and on none otherwise.
struct CodeRange {
  std::uintptr_t lo = 0, hi = 0;     // [lo, hi)
  std::size_t name_at = 0, name_n = 0;  // its path in g_crash_paths
};
constexpr std::size_t kCodeRangesMax = 256;
CodeRange g_code[kCodeRangesMax];
volatile sig_atomic_t g_code_n = 0;

void WriteAll(const char* s, std::size_t n) {
  while (n > 0) {
    const ssize_t w = write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<std::size_t>(w);
  }
}
void WriteText(const char* s) { WriteAll(s, std::strlen(s)); }

// The faulting instruction's address, where this machine's context is known.
std::uintptr_t FaultingInstruction(void* context) {
  const auto* uc = static_cast<const ucontext_t*>(context);
  if (uc == nullptr) return 0;
#if defined(__x86_64__)
  return static_cast<std::uintptr_t>(uc->uc_mcontext.gregs[REG_RIP]);
#elif defined(__aarch64__)
  return static_cast<std::uintptr_t>(uc->uc_mcontext.pc);
#else
  return 0;
#endif
}

void CrashHandler(int sig, siginfo_t* info, void* context) {
  char num[16];
  int k = 0;
  char rev[16];
  int v = sig;
  do {
    rev[k++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v > 0 && k < 15);
  for (int i = 0; i < k; ++i) num[i] = rev[k - 1 - i];
  num[k] = '\0';
  WriteText("formica: crashed (signal ");
  WriteText(num);
  // A signal sent (kill, raise) has no faulting instruction; a fault has one.
  const bool sent = info != nullptr && info->si_code <= 0;
  const std::uintptr_t pc = sent ? 0 : FaultingInstruction(context);
  const CodeRange* in = nullptr;
  for (sig_atomic_t i = 0; pc != 0 && i < g_code_n; ++i) {
    if (pc >= g_code[i].lo && pc < g_code[i].hi) in = &g_code[i];
  }
  if (in != nullptr) {
    WriteText(") in the code of the plug-in ");
    WriteAll(g_crash_paths + in->name_at, in->name_n);
    WriteText("\n");
  } else if (pc != 0) {
    WriteText(") outside every plug-in's own code (in formica or a library it uses, perhaps called from a plug-in); "
              "plug-ins loaded: ");
    if (g_crash_paths_ready) WriteText(g_crash_paths);
    WriteText("\n");
  } else {
    WriteText(sent ? ", sent by kill or raise" : "");
    WriteText("); plug-ins loaded: ");
    if (g_crash_paths_ready) WriteText(g_crash_paths);
    WriteText(" \xe2\x80\x94 a crash inside a plug-in's code is the plug-in's\n");
  }
  // SA_RESETHAND restored the default action; SA_NODEFER lets it act now.
  raise(sig);
}

// Records the executable segments of each loaded object whose canonical path is `path`.
struct RangeSearch {
  std::string path;
  std::size_t name_at, name_n;
};
int AddRanges(struct dl_phdr_info* info, std::size_t, void* data) {
  const auto* want = static_cast<const RangeSearch*>(data);
  if (info->dlpi_name == nullptr || info->dlpi_name[0] == '\0') return 0;
  std::error_code ec;
  if (fs::weakly_canonical(info->dlpi_name, ec).string() != want->path) return 0;
  for (int i = 0; i < info->dlpi_phnum && g_code_n < static_cast<sig_atomic_t>(kCodeRangesMax); ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_LOAD || (ph.p_flags & PF_X) == 0) continue;
    CodeRange& r = g_code[g_code_n];
    r.lo = info->dlpi_addr + ph.p_vaddr;
    r.hi = r.lo + ph.p_memsz;
    r.name_at = want->name_at;
    r.name_n = want->name_n;
    g_code_n = g_code_n + 1;
  }
  return 0;
}

}  // namespace

void CheckPluginFile(const std::string& path) { CheckLibraryFile(path); }

std::string CanonicalPluginPath(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::canonical(path, ec);
  if (ec) p = fs::absolute(path, ec).lexically_normal();
  return p.string();
}

std::string LoadPlugin(const std::string& path, Registry& registry) {
  const std::uint64_t hash = HashLibrary(path);
  const std::string canonical = CanonicalPluginPath(path);
  if (registry.FindPlugin(canonical) != nullptr) return canonical;
  const PluginEntry& entry = OpenEntry(path, canonical);
  // Registration into a registry of its own, merged only when all went well.
  Registry staged;
  staged.set_origin(canonical);
  try {
    entry.register_plugin(staged);
  } catch (const ConfigError& e) {
    // The registry's refusals (invalid declarations, an id registered twice by
    // this plug-in) are located at the library; anything else is the plug-in's own.
    if (e.location() == canonical) throw ConfigError(path, "", e.message());
    throw ConfigError(path, "", std::string("its registration threw: ") + e.what());
  } catch (const std::exception& e) {
    throw ConfigError(path, "", std::string("its registration threw: ") + e.what());
  } catch (...) {
    throw ConfigError(path, "", "its registration threw a non-standard exception");
  }
  try {
    registry.Merge(std::move(staged));
  } catch (const ConfigError& e) {
    throw ConfigError(path, "", e.message());
  }
  registry.AddLoadedPlugin({canonical, entry.name ? entry.name : fs::path(canonical).stem().string(),
                            Hex64(hash)});
  return canonical;
}

std::string ResolvePluginEntry(const std::string& entry, const std::string& world_file) {
  fs::path p(entry);
  if (p.is_relative()) p = fs::path(world_file).parent_path() / p;
  return p.lexically_normal().string();
}

namespace {

// `follow_world`: an experiment file's `world:` is followed once (a world file
// has no `world:` key; a chain of them is not followed further).
std::vector<PluginReference> ReferencesOf(const std::string& file, bool follow_world) {
  std::optional<ConfigNode> root;
  try {
    root = ConfigNode::LoadFile(file);
  } catch (const ConfigError&) {
    return {};  // reading the file for real says why
  }
  if (!root->IsMap()) return {};
  std::vector<PluginReference> refs;
  // Only a world file has `plugins:` (one with an `engine` key): a key another file may not
  // have is never loaded from (reading that file says it is unknown).
  if (auto list = root->Has("engine") ? root->Find("plugins") : std::nullopt) {
    if (!list->IsSequence()) list->Fail(kPluginsListExpected);
    for (const ConfigNode& e : list->Elements()) refs.push_back({ResolvePluginEntry(e.AsString(), file), e.Location()});
  }
  // An experiment file: its world, relative to it.
  if (auto world = root->Find("world"); follow_world && world && world->IsScalar()) {
    for (PluginReference& r : ReferencesOf(ResolvePluginEntry(world->AsString(), file), false)) {
      refs.push_back(std::move(r));
    }
  }
  return refs;
}

}  // namespace

std::vector<PluginReference> PluginReferencesOfFile(const std::string& file) { return ReferencesOf(file, true); }

void InstallPluginCrashReport(const Registry& registry) {
  if (registry.plugins().empty()) return;
  g_crash_paths_ready = 0;
  g_code_n = 0;
  std::string text;
  std::vector<RangeSearch> searches;
  for (const LoadedPlugin& p : registry.plugins()) {
    if (!text.empty()) text += ", ";
    if (text.size() + p.path.size() < kCrashTextMax) searches.push_back({p.path, text.size(), p.path.size()});
    text += p.path;
  }
  const std::size_t n = std::min(text.size(), kCrashTextMax - 1);
  std::memcpy(g_crash_paths, text.data(), n);
  g_crash_paths[n] = '\0';
  g_crash_paths_ready = 1;
  for (RangeSearch& r : searches) dl_iterate_phdr(AddRanges, &r);
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_sigaction = CrashHandler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_SIGINFO | SA_RESETHAND | SA_NODEFER;
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL}) sigaction(sig, &sa, nullptr);
}

}  // namespace formica
