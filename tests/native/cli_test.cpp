// The command-line tool as users and scripts call it: output, JSON fields and exit statuses
// fixed by OPERATIONS.md.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace {

struct Result {
  int status;
  std::string out;  // stdout and stderr together
};

Result run_cli(const std::string& args) {
  const std::string command = std::string(POLYLAB_CLI_PATH) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "polylab_cli_" + name;
}

// A minimal HTTP/1.0 server on 127.0.0.1 for the CLI's downloads: serves `files` by path
// (404 otherwise), one connection at a time, until destroyed.
class LocalHttpServer {
 public:
  explicit LocalHttpServer(std::map<std::string, std::string> files) : files_(std::move(files)) {
    listener_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof(address));
    socklen_t length = sizeof(address);
    getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
    listen(listener_, 8);
    thread_ = std::thread([this] { serve(); });
  }
  ~LocalHttpServer() {
    stopping_ = true;
    shutdown(listener_, SHUT_RDWR);
    close(listener_);
    thread_.join();
  }
  std::string url(const std::string& path) const {
    return "http://127.0.0.1:" + std::to_string(port_) + path;
  }

 private:
  void serve() {
    while (!stopping_) {
      const int client = accept(listener_, nullptr, nullptr);
      if (client < 0) return;
      std::string request;
      char buffer[4096];
      ssize_t n;
      while (request.find("\r\n\r\n") == std::string::npos &&
             (n = read(client, buffer, sizeof(buffer))) > 0)
        request.append(buffer, size_t(n));
      const size_t start = request.find(' ') + 1;
      const std::string path = request.substr(start, request.find(' ', start) - start);
      const auto it = files_.find(path.substr(0, path.find('?')));
      const std::string body = it == files_.end() ? "not found" : it->second;
      const std::string response =
          std::string(it == files_.end() ? "HTTP/1.0 404 Not Found" : "HTTP/1.0 200 OK") +
          "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
      for (size_t sent = 0; sent < response.size();) {
        const ssize_t k = write(client, response.data() + sent, response.size() - sent);
        if (k <= 0) break;
        sent += size_t(k);
      }
      close(client);
    }
  }

  std::map<std::string, std::string> files_;
  int listener_ = -1;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace

TEST(Cli, InfoJsonHasTheFixedFields) {
  const Result r = run_cli("info sample:torus --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], 4608);
  EXPECT_EQ(j["edges"], 13824);
  EXPECT_EQ(j["faces"], 9216);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundary_loops"], 0);
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_EQ(j["bbox"]["min"].size(), 3u);
  EXPECT_NEAR(j["bbox"]["max"][0].get<double>(), 1.4, 1e-12);
}

TEST(Cli, PointCloudInfo) {
  const auto j = nlohmann::json::parse(run_cli("info sample:points-sphere --json").out);
  EXPECT_EQ(j["vertices"], 20000);
  EXPECT_EQ(j["faces"], 0);
  EXPECT_EQ(j["point_cloud"], true);
}

TEST(Cli, ConvertKeepsTheModel) {
  for (const char* ext : {"obj", "off", "ply", "stl", "glb", "gltf"}) {
    const std::string path = temp_path(std::string("cube.") + ext);
    const Result c = run_cli("convert sample:cube " + path);
    ASSERT_EQ(c.status, 0) << c.out;
    const auto j = nlohmann::json::parse(run_cli("info " + path + " --json").out);
    EXPECT_EQ(j["vertices"], 2402) << ext;
    EXPECT_EQ(j["faces"], 4800) << ext;
    EXPECT_EQ(j["genus"], 0) << ext;
  }
  const Result text = run_cli("info sample:bunny");
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("genus"), std::string::npos);
}

TEST(Cli, BadInputGivesOneLineAndNonZeroStatus) {
  const Result missing = run_cli("info /no/such/file.ply");
  EXPECT_EQ(missing.status, 1);
  EXPECT_EQ(missing.out, "polylab: cannot open '/no/such/file.ply'\n");
  const std::string broken = temp_path("broken.obj");
  FILE* f = std::fopen(broken.c_str(), "w");
  std::fputs("v 0 0 0\nv 1 0 0\nf 1 2 3\n", f);
  std::fclose(f);
  const Result bad = run_cli("info " + broken);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("OBJ line 3: vertex index 3 is out of range"), std::string::npos)
      << bad.out;
  EXPECT_EQ(run_cli("convert sample:cube out.docx").status, 1);
  EXPECT_EQ(run_cli("info sample:teapot").status, 1);
  EXPECT_EQ(run_cli("frobnicate").status, 2);
  EXPECT_EQ(run_cli("").status, 2);
}

TEST(Cli, OpsListsEveryOperationWithItsParameters) {
  const Result text = run_cli("ops");
  ASSERT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("mesh.fill_holes"), std::string::npos);
  EXPECT_NE(text.out.find("max_hole_edges (int, 3..2000, default 500, edges)"), std::string::npos)
      << text.out;
  const auto j = nlohmann::json::parse(run_cli("ops --json").out);
  ASSERT_TRUE(j.is_array());
  bool found = false;
  for (const auto& op : j)
    if (op["name"] == "mesh.normals") {
      found = true;
      EXPECT_EQ(op["params"][0]["name"], "weighting");
      EXPECT_EQ(op["params"][0]["choices"], nlohmann::json::array({"angle", "area"}));
    }
  EXPECT_TRUE(found);
}

TEST(Cli, ModelsComeFromHttpAddresses) {
  const std::string tetrahedron =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  LocalHttpServer server({{"/models/tet%20one.obj", tetrahedron}});
  const Result info = run_cli("info '" + server.url("/models/tet%20one.obj?v=2") + "' --json");
  ASSERT_EQ(info.status, 0) << info.out;
  const auto stats = nlohmann::json::parse(info.out);
  EXPECT_EQ(stats["faces"], 4);
  EXPECT_EQ(stats["genus"], 0);
  // The older link form url:ADDRESS, and an address as a reference model.
  const Result distance = run_cli("run measure.distance sample:cube --param reference=url:" +
                                  server.url("/models/tet%20one.obj") + " --json");
  ASSERT_EQ(distance.status, 0) << distance.out;
  EXPECT_GT(nlohmann::json::parse(distance.out)["hausdorff_ratio"].get<double>(), 0.01);
  const Result missing = run_cli("info " + server.url("/models/gone.obj"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("HTTP 404"), std::string::npos) << missing.out;
  const Result nameless = run_cli("info " + server.url("/"));
  EXPECT_EQ(nameless.status, 1);
  EXPECT_NE(nameless.out.find("does not end in a file name"), std::string::npos) << nameless.out;
}

TEST(Cli, SchemaDescribesWhatInfoAndOpsPrint) {
  const Result r = run_cli("schema");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto schema = nlohmann::json::parse(r.out);
  std::vector<std::string> stats_keys;
  for (const auto& member : schema["types"]["MeshStats"]["type"]["object"])
    stats_keys.push_back(member["name"]);
  const auto info = nlohmann::json::parse(run_cli("info sample:cube --json").out);
  for (const std::string& key : stats_keys) {
    if (key == "volume") continue;  // closed meshes only
    EXPECT_TRUE(info.contains(key)) << key;
  }
  EXPECT_EQ(info.size(), stats_keys.size());
  EXPECT_NE(run_cli("ops").out.find("after Taubin 1995"), std::string::npos);
}

TEST(Cli, RunAndPipelines) {
  const std::string out = temp_path("normalized.ply");
  const Result r = run_cli("run mesh.normalize sample:bunny " + out + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto figures = nlohmann::json::parse(r.out);
  EXPECT_NEAR(figures["scale"].get<double>(), 1.0 / 9.907325, 1e-6);
  const auto info = nlohmann::json::parse(run_cli("info " + out + " --json").out);
  EXPECT_NEAR(info["bbox"]["max"][0].get<double>() - info["bbox"]["min"][0].get<double>(), 1.0,
              1e-6);

  // A pipeline as a link holds it: cut holes... here, flip twice and fill nothing.
  const Result p = run_cli(
      "run mesh.flip_orientation --then mesh.flip_orientation --then mesh.fill_holes --param "
      "max_hole_edges=10 sample:torus " +
      temp_path("p.obj") + " --json");
  ASSERT_EQ(p.status, 0) << p.out;
  const auto steps = nlohmann::json::parse(p.out);
  EXPECT_TRUE(steps.contains("mesh.flip_orientation"));
  EXPECT_TRUE(steps.contains("mesh.flip_orientation#2"));
  EXPECT_EQ(steps["mesh.fill_holes"]["holes_filled"], 0);
  EXPECT_EQ(steps["mesh.fill_holes"]["filled"]["max"], 0.0)
      << "the field summary is printed under its name";
  const auto torus = nlohmann::json::parse(run_cli("info " + temp_path("p.obj") + " --json").out);
  EXPECT_GT(torus["volume"].get<double>(), 0) << "flipped twice: outward again";
}

TEST(Cli, RunRefusesBadOperationsAndParameters) {
  Result r = run_cli("run mesh.fill_holez sample:cube");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "polylab: unknown operation 'mesh.fill_holez'; did you mean mesh.fill_holes?\n");
  r = run_cli("run mesh.fill_holes sample:cube --param max_hole_edges=1");
  EXPECT_EQ(
      r.out,
      "polylab: mesh.fill_holes: parameter 'max_hole_edges' must be between 3 and 2000 (got 1)\n");
  r = run_cli("run mesh.fill_holes sample:cube --param holes=1");
  EXPECT_NE(r.out.find("unknown parameter 'holes'"), std::string::npos);
  r = run_cli("run mesh.fill_holes sample:points-cube");
  EXPECT_EQ(r.out,
            "polylab: mesh.fill_holes needs a mesh with faces; this model is a point cloud\n");
  EXPECT_EQ(run_cli("run mesh.normalize").status, 1);
  EXPECT_EQ(run_cli("run mesh.normalize sample:cube --param scale=2").status, 1);
  // Nothing is written when the run fails.
  const std::string out = temp_path("never.ply");
  std::remove(out.c_str());
  EXPECT_EQ(run_cli("run mesh.fill_holes sample:points-cube " + out).status, 1);
  EXPECT_EQ(std::fopen(out.c_str(), "rb"), nullptr);
}

// A second model passed as a parameter: a file, a sample, or the pipeline's own input.
TEST(Cli, ReferenceModelsForDistances) {
  const std::string simplified = temp_path("bunny10.ply");
  Result r =
      run_cli("run simplify.qem sample:bunny " + simplified + " --param target_ratio=0.1 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["faces_after"], 366);
  r = run_cli("run measure.distance " + simplified + " --param reference=sample:bunny --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto from_sample = nlohmann::json::parse(r.out);
  EXPECT_GT(from_sample["hausdorff_ratio"].get<double>(), 0.001);
  EXPECT_LT(from_sample["hausdorff_ratio"].get<double>(), 0.015);
  EXPECT_EQ(from_sample["distance"]["count"], 185) << "a per-vertex field on the simplified mesh";
  const std::string bunny = temp_path("bunny.ply");
  ASSERT_EQ(run_cli("convert sample:bunny " + bunny).status, 0);
  r = run_cli("run measure.distance " + simplified + " --param reference=" + bunny + " --json");
  EXPECT_EQ(nlohmann::json::parse(r.out)["hausdorff_ratio"], from_sample["hausdorff_ratio"]);
  r = run_cli(
      "run simplify.qem --param target_ratio=0.1 --then measure.distance --param "
      "reference=original sample:bunny --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["measure.distance"]["hausdorff_ratio"],
            from_sample["hausdorff_ratio"]);
  r = run_cli("run measure.distance sample:bunny --param reference=/nonexistent/file.ply");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("/nonexistent/file.ply"), std::string::npos) << r.out;
}

TEST(Cli, ParametrizationWritesUvsWithSeams) {
  const std::string out = temp_path("flat.obj");
  const Result r =
      run_cli("run param.arap sample:torus " + out + " --param init=mean_value --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto figures = nlohmann::json::parse(r.out);
  EXPECT_EQ(figures["charts"], 1);
  EXPECT_GT(figures["seam_edges"].get<double>(), 0);
  EXPECT_LT(figures["energy_after"].get<double>(), figures["energy_before"].get<double>());
  EXPECT_TRUE(figures["angle_distortion"].contains("median"));
  FILE* f = fopen(out.c_str(), "r");
  ASSERT_NE(f, nullptr);
  size_t vt = 0, slashed_faces = 0;
  char line[512];
  while (fgets(line, sizeof line, f)) {
    if (std::strncmp(line, "vt ", 3) == 0) ++vt;
    if (std::strncmp(line, "f ", 2) == 0 && std::strchr(line, '/')) ++slashed_faces;
  }
  fclose(f);
  EXPECT_GT(vt, 4608u);  // more corners than vertices: the seams
  EXPECT_EQ(slashed_faces, 9216u);
  const Result bad = run_cli("run param.tutte sample:points-torus " + temp_path("x.obj"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("point cloud"), std::string::npos) << bad.out;
}

TEST(Cli, ReconstructsAPointCloudAndExtractsFields) {
  const std::string out = temp_path("torus_recon.ply");
  const Result r =
      run_cli("run recon.level_set sample:points-torus " + out + " --param resolution=64 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto figures = nlohmann::json::parse(r.out);
  EXPECT_EQ(figures["genus"], 1);
  EXPECT_EQ(figures["boundary_loops"], 0);
  const auto info = nlohmann::json::parse(run_cli("info " + out + " --json").out);
  EXPECT_EQ(info["genus"], 1);
  EXPECT_TRUE(info["manifold"].get<bool>());
  const Result mc = run_cli("run iso.marching_cubes sample:sphere " + temp_path("two.ply") +
                            " --param field=two_spheres --json");
  ASSERT_EQ(mc.status, 0) << mc.out;
  EXPECT_EQ(nlohmann::json::parse(mc.out)["components"], 2);
  const Result bad = run_cli("run iso.marching_cubes sample:sphere --param field=teapot");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("teapot"), std::string::npos) << bad.out;
}

TEST(Cli, RegistersAMovedScanToItsTarget) {
  const std::string moved = temp_path("moved.ply"), back = temp_path("back.ply");
  ASSERT_EQ(run_cli("run register.pairs sample:points-bunny " + moved +
                    " --param \"pairs=0 0 0 > 0.5 0.2 0; 1 0 0 > 1.49 0.37 0; 0 1 0 > 0.33 1.18 0; "
                    "0 0 1 > 0.5 0.2 1\" --json")
                .status,
            0);
  const Result r = run_cli("run register.icp " + moved + " " + back +
                           " --param target=sample:points-bunny --param init=coarse --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto figures = nlohmann::json::parse(r.out);
  EXPECT_LT(figures["rms_ratio"].get<double>(), 1e-6);
  EXPECT_TRUE(figures["converged"].get<bool>());
  const Result none = run_cli("run register.pairs sample:points-bunny --param pairs=");
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.out.find("at least 3 point pairs"), std::string::npos) << none.out;
}
