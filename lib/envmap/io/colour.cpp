#include <OpenColorIO/OpenColorIO.h>
#include <envmap/core/error.h>
#include <envmap/io/colour.h>

#include <cmath>
#include <cstdlib>

namespace OCIO = OCIO_NAMESPACE;

namespace envmap {
namespace {

void applyProcessor(Image& img, const OCIO::ConstProcessorRcPtr& proc) {
    if (img.channels < 3) {
        // Grey images: run the transform on (v, v, v) and keep one channel.
        auto cpu = proc->getDefaultCPUProcessor();
        for (int j = 0; j < img.height; ++j)
            for (int i = 0; i < img.width; ++i) {
                float* p = img.at(i, j);
                float rgb[3] = {p[0], p[0], p[0]};
                cpu->applyRGB(rgb);
                p[0] = rgb[0];
            }
        return;
    }
    auto cpu = proc->getDefaultCPUProcessor();
    const ptrdiff_t px = static_cast<ptrdiff_t>(img.channels) * sizeof(float);
    OCIO::PackedImageDesc desc(img.pixels.data(), img.width, img.height, 3, OCIO::BIT_DEPTH_F32,
                               sizeof(float), px, px * img.width);
    cpu->apply(desc);
}

OCIO::ConstProcessorRcPtr srgbProcessor(OCIO::TransformDirection dir) {
    auto t = OCIO::ExponentWithLinearTransform::Create();
    const double gamma[4] = {2.4, 2.4, 2.4, 1.0}, offset[4] = {0.055, 0.055, 0.055, 0.0};
    t->setGamma(gamma);
    t->setOffset(offset);
    t->setNegativeStyle(OCIO::NEGATIVE_MIRROR);
    t->setDirection(dir);
    return OCIO::Config::CreateRaw()->getProcessor(t);
}

}  // namespace

void srgbToLinear(Image& img) {
    applyProcessor(img, srgbProcessor(OCIO::TRANSFORM_DIR_FORWARD));
}
void linearToSrgb(Image& img) {
    applyProcessor(img, srgbProcessor(OCIO::TRANSFORM_DIR_INVERSE));
}

void convertColourSpace(Image& img, const std::string& from, const std::string& to,
                        const std::string& configPath) {
    if (from == to) return;
    OCIO::ConstConfigRcPtr config;
    try {
        if (!configPath.empty()) {
            config = OCIO::Config::CreateFromFile(configPath.c_str());
        } else {
            const char* env = std::getenv("OCIO");
            if (!env || !*env)
                throw Error(ErrorKind::Usage,
                            "colour space conversion " + from + " -> " + to +
                                " needs an OpenColorIO config",
                            Remedy::OcioConfig);
            config = OCIO::Config::CreateFromEnv();
        }
        applyProcessor(img, config->getProcessor(from.c_str(), to.c_str()));
    } catch (const OCIO::Exception& e) {
        throw Error(ErrorKind::Usage, std::string("OpenColorIO: ") + e.what());
    }
}

}  // namespace envmap
