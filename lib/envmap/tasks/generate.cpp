#include <envmap/io/detect.h>
#include <envmap/tasks/generate.h>

namespace envmap {

std::vector<double> generateFile(const GenerateOptions& o) {
    LayoutSpec s =
        LayoutSpec::withSize(o.layout.kind, o.size, o.layout.convention, o.layout.arrangement);
    WriteOptions wo = o.write;
    wo.sourceType = PixelType::Float;
    checkOutput(o.output, wo);  // before the work
    auto L = makeLayout(s);
    const Environment env = proceduralSky(o.sky);
    Image img = rasterize(env, *L, o.supersample);
    tagLayout(img, s);
    img.metadata["ImageDescription"] = "envmap procedural sky";
    img.metadata["Software"] = "envmap generate";
    writeImage(o.output, img, wo);
    return environmentFlux(env);
}

}  // namespace envmap
