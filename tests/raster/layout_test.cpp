// Item-buffer layouts (the atlas is tiled by its faces, the face frames are orthonormal camera frames)
// and the receiver's tangent frame.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "raster/item_buffer.h"

namespace ff {
namespace {

// Frames are built from 0/±1 entries (faces) or a few flops (tangentFrame): 1e-15 is ~10 ulps of 1.
constexpr double kFrameTolerance = 1e-15;

void expectTiled(const ItemBufferLayout& l) {
    std::vector<int> cover(static_cast<size_t>(l.width) * static_cast<size_t>(l.height), 0);
    for (const FaceRect& f : l.faces) {
        ASSERT_GE(f.x0, 0);
        ASSERT_GE(f.y0, 0);
        ASSERT_LE(f.x0 + f.width, l.width);
        ASSERT_LE(f.y0 + f.height, l.height);
        for (int j = f.y0; j < f.y0 + f.height; ++j)
            for (int i = f.x0; i < f.x0 + f.width; ++i)
                ++cover[static_cast<size_t>(j) * static_cast<size_t>(l.width) + static_cast<size_t>(i)];
    }
    for (size_t k = 0; k < cover.size(); ++k) ASSERT_EQ(cover[k], 1) << l.describe() << " pixel " << k;
}

void expectCameraFrame(const FaceRect& f) {
    for (const Vec3& a : {f.forward, f.right, f.up}) EXPECT_NEAR(length(a), 1.0, kFrameTolerance);
    EXPECT_NEAR(dot(f.forward, f.right), 0.0, kFrameTolerance);
    EXPECT_NEAR(dot(f.forward, f.up), 0.0, kFrameTolerance);
    EXPECT_NEAR(dot(f.right, f.up), 0.0, kFrameTolerance);
    // GL's eye space: x right, y up, looking down -z, so right × up = -forward.
    EXPECT_NEAR(length(cross(f.right, f.up) + f.forward), 0.0, kFrameTolerance);
}

TEST(ItemBufferLayout, HemicubeAtlasIsTiledByItsFiveFaces) {
    for (int n : {2, 4, 16, 128}) {
        const ItemBufferLayout l = ItemBufferLayout::hemicube(n);
        EXPECT_EQ(l.width, n);
        EXPECT_EQ(l.height, 3 * n);
        ASSERT_EQ(l.faces.size(), 5u);
        expectTiled(l);
        // Square pixels of side 2/N on every face, all faces at distance 1.
        for (const FaceRect& f : l.faces) {
            EXPECT_EQ(2.0 * f.sMax / f.width, 2.0 / n);
            EXPECT_EQ((f.tMax - f.tMin) / f.height, 2.0 / n);
            expectCameraFrame(f);
        }
        EXPECT_EQ(l.faces[0].forward, Vec3(0, 0, 1));
        EXPECT_EQ(l.faces[1].forward, Vec3(1, 0, 0));
        EXPECT_EQ(l.faces[2].forward, Vec3(-1, 0, 0));
        EXPECT_EQ(l.faces[3].forward, Vec3(0, 1, 0));
        EXPECT_EQ(l.faces[4].forward, Vec3(0, -1, 0));
        for (size_t k = 1; k < 5; ++k) {
            EXPECT_EQ(l.faces[k].up, Vec3(0, 0, 1));
            EXPECT_EQ(l.faces[k].tMin, 0.0);
            EXPECT_EQ(l.faces[k].tMax, 1.0);
        }
    }
}

TEST(ItemBufferLayout, PlaneIsOneFace) {
    const ItemBufferLayout l = ItemBufferLayout::plane(64, 3.0);
    EXPECT_EQ(l.width, 64);
    EXPECT_EQ(l.height, 64);
    ASSERT_EQ(l.faces.size(), 1u);
    expectTiled(l);
    expectCameraFrame(l.faces[0]);
    EXPECT_EQ(l.faces[0].forward, Vec3(0, 0, 1));
    EXPECT_EQ(l.faces[0].sMax, 3.0);
    EXPECT_EQ(l.faces[0].tMin, -3.0);
}

TEST(ItemBufferLayout, FaceCoordinatesAreExactlyAntisymmetric) {
    // Mirrored pixels must see mirrored rays and get identical weights.
    const ItemBufferLayout cube = ItemBufferLayout::hemicube(254);
    const ItemBufferLayout plane = ItemBufferLayout::plane(126, 2.7);
    for (const FaceRect* f : {&cube.faces[0], &cube.faces[3], &plane.faces[0]}) {
        EXPECT_EQ(faceS(*f, 0), -f->sMax);
        EXPECT_EQ(faceS(*f, f->width), f->sMax);
        EXPECT_EQ(faceT(*f, f->height), f->tMax);
        for (int i = 0; i <= f->width; ++i) {
            EXPECT_EQ(faceS(*f, f->width - i), -faceS(*f, i));
            const double c = i + 0.5;
            EXPECT_EQ(faceS(*f, f->width - c), -faceS(*f, c));
        }
    }
    EXPECT_EQ(faceT(cube.faces[1], 0), 0.0);
    EXPECT_EQ(faceT(cube.faces[1], 127), 1.0);
    EXPECT_EQ(faceT(cube.faces[1], 0.5), 0.5 / 127);
}

void expectTangentFrame(const Vec3& n) {
    Vec3 u, v;
    tangentFrame(n, u, v);
    EXPECT_NEAR(length(u), 1.0, kFrameTolerance) << n.x << " " << n.y << " " << n.z;
    EXPECT_NEAR(length(v), 1.0, kFrameTolerance) << n.x << " " << n.y << " " << n.z;
    EXPECT_NEAR(dot(u, v), 0.0, kFrameTolerance) << n.x << " " << n.y << " " << n.z;
    EXPECT_NEAR(dot(u, n), 0.0, kFrameTolerance) << n.x << " " << n.y << " " << n.z;
    EXPECT_NEAR(dot(v, n), 0.0, kFrameTolerance) << n.x << " " << n.y << " " << n.z;
    EXPECT_NEAR(length(cross(u, v) - n), 0.0, kFrameTolerance) << n.x << " " << n.y << " " << n.z;
}

TEST(TangentFrame, RightHandedOrthonormalForRandomAndPolarNormals) {
    std::mt19937_64 rng(20240611);
    std::normal_distribution<double> gauss;
    for (int k = 0; k < 1000; ++k) {
        const Vec3 g{gauss(rng), gauss(rng), gauss(rng)};
        expectTangentFrame(g / length(g));
    }
    expectTangentFrame({0, 0, 1});
    expectTangentFrame({0, 0, -1});
    for (double e : {1e-3, 1e-6, 1e-9, 1e-12, 1e-15}) {
        for (const Vec3& d : {Vec3(e, 0, 0), Vec3(0, -e, 0), Vec3(e, e, 0)}) {
            const Vec3 nearDown = Vec3(0, 0, -1) + d;
            expectTangentFrame(nearDown / length(nearDown));
            const Vec3 nearUp = Vec3(0, 0, 1) + d;
            expectTangentFrame(nearUp / length(nearUp));
        }
    }
    Vec3 u, v;
    tangentFrame({0, 0, 1}, u, v);  // the frame the hemicube tests assume: u = x, v = y
    EXPECT_EQ(u, Vec3(1, 0, 0));
    EXPECT_EQ(v, Vec3(0, 1, 0));
}

}  // namespace
}  // namespace ff
