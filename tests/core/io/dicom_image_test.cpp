#include "io/dicom_image.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "io/phantom_file.h"

namespace needlelab {
namespace {

namespace fs = std::filesystem;

/// The header of a one-sample-per-pixel slice; High Bit is Bits Stored − 1.
void putHeader(DcmDataset* ds, const char* instance_uid, const char* photometric, Uint16 rows, Uint16 columns,
               Uint16 bits_allocated, Uint16 bits_stored, Uint16 representation) {
  ds->putAndInsertString(DCM_SOPClassUID, UID_SecondaryCaptureImageStorage);
  ds->putAndInsertString(DCM_SOPInstanceUID, instance_uid);
  ds->putAndInsertString(DCM_PhotometricInterpretation, photometric);
  ds->putAndInsertUint16(DCM_SamplesPerPixel, 1);
  ds->putAndInsertUint16(DCM_Rows, rows);
  ds->putAndInsertUint16(DCM_Columns, columns);
  ds->putAndInsertUint16(DCM_BitsAllocated, bits_allocated);
  ds->putAndInsertUint16(DCM_BitsStored, bits_stored);
  ds->putAndInsertUint16(DCM_HighBit, static_cast<Uint16>(bits_stored - 1));
  ds->putAndInsertUint16(DCM_PixelRepresentation, representation);
}

/// A 16-bit 4 × 3 MONOCHROME2 slice written by DCMTK, with the given spacing tag.
fs::path writeDicom(const fs::path& file, const DcmTagKey& spacing_tag, const char* spacing, bool window) {
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.1", "MONOCHROME2", 3, 4, 16, 12, 0);
  if (spacing) ds->putAndInsertString(spacing_tag, spacing);
  if (window) {
    ds->putAndInsertString(DCM_WindowCenter, "1000");
    ds->putAndInsertString(DCM_WindowWidth, "1001");
  }
  const Uint16 pixels[12] = {0, 500, 1000, 1500, 2000, 4095, 0, 0, 0, 0, 0, 600};
  ds->putAndInsertUint16Array(DCM_PixelData, pixels, 12);
  EXPECT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
  return file;
}

TEST(DicomSlice, AWrittenSliceIsReadBackWithItsSpacingAndWindow) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_dicom_test";
  fs::create_directories(dir);
  // PixelSpacing is (row spacing, column spacing): y 0.5 mm between rows, x 0.25 between columns.
  const fs::path f = writeDicom(dir / "slice.dcm", DCM_PixelSpacing, "0.5\\0.25", true);
  ASSERT_TRUE(looksLikeDicom(f));
  const DicomSlice s = loadDicomSlice(f);
  EXPECT_EQ(s.width, 4);
  EXPECT_EQ(s.height, 3);
  EXPECT_EQ(s.bits_allocated, 16);
  ASSERT_TRUE(s.has_spacing);
  EXPECT_DOUBLE_EQ(s.spacing_mm[0], 0.25);
  EXPECT_DOUBLE_EQ(s.spacing_mm[1], 0.5);
  EXPECT_DOUBLE_EQ(s.window_center, 1000.0);
  EXPECT_DOUBLE_EQ(s.window_width, 1001.0);
  // The linear window: c − 0.5 − (w − 1)/2 = 500 is black, 1500 white, 1000 mid-grey.
  EXPECT_EQ(s.gray[0], 0);
  EXPECT_EQ(s.gray[1], 0);
  EXPECT_EQ(s.gray[2], 128);
  EXPECT_EQ(s.gray[3], 255);
  EXPECT_EQ(s.gray[5], 255);
  // ImagerPixelSpacing when there is no PixelSpacing; the pixel range without a window.
  const DicomSlice t = loadDicomSlice(writeDicom(dir / "imager.dcm", DCM_ImagerPixelSpacing, "0.2\\0.1", false));
  ASSERT_TRUE(t.has_spacing);
  EXPECT_DOUBLE_EQ(t.spacing_mm[0], 0.1);
  EXPECT_DOUBLE_EQ(t.window_center, 4095.0 / 2);
  EXPECT_DOUBLE_EQ(t.window_width, 4095.0);
  EXPECT_EQ(t.gray[5], 255);
  EXPECT_EQ(t.gray[0], 0);
  EXPECT_FALSE(loadDicomSlice(writeDicom(dir / "none.dcm", DCM_PixelSpacing, nullptr, true)).has_spacing);
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(DicomSlice, An8BitMonochrome1SliceIsReadInverted) {
  const fs::path file = fs::temp_directory_path() / "needlelab_dicom_8bit.dcm";
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.2", "MONOCHROME1", 1, 3, 8, 8, 0);  // 0 is white
  const Uint8 pixels[4] = {10, 110, 210, 0};  // padded to an even length
  ds->putAndInsertUint8Array(DCM_PixelData, pixels, 4);
  ASSERT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
  const DicomSlice s = loadDicomSlice(file);
  EXPECT_EQ(s.bits_allocated, 8);
  EXPECT_EQ(s.width, 3);
  EXPECT_FALSE(s.has_spacing);
  // The pixel range 10–210 as the window, inverted: 10 white, 210 black, 110 mid-grey.
  EXPECT_EQ(s.gray[0], 255);
  EXPECT_EQ(s.gray[2], 0);
  EXPECT_NEAR(s.gray[1], 128, 1);
  fs::remove(file);
}

TEST(DicomSlice, Signed12BitSamplesAreSignExtendedAndOverlayBitsIgnored) {
  const fs::path file = fs::temp_directory_path() / "needlelab_dicom_12bit.dcm";
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.3", "MONOCHROME2", 1, 3, 16, 12, 1);
  ds->putAndInsertString(DCM_WindowCenter, "0");
  ds->putAndInsertString(DCM_WindowWidth, "2001");
  // −1000 as 12-bit two's complement (0xC18), 0, and 1000 with an overlay bit (bit 15) set.
  const Uint16 pixels[3] = {0x0C18, 0x0000, static_cast<Uint16>(0x8000 | 1000)};
  ds->putAndInsertUint16Array(DCM_PixelData, pixels, 3);
  ASSERT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
  const DicomSlice s = loadDicomSlice(file);
  EXPECT_EQ(s.gray[0], 0);    // −1000: the window's bottom
  EXPECT_EQ(s.gray[1], 128);  // 0: the centre
  EXPECT_EQ(s.gray[2], 255);  // 1000, the overlay bit ignored
  fs::remove(file);
}

TEST(DicomSlice, ACorruptFileIsRefusedWithTheFileAndTheReason) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_dicom_bad";
  fs::create_directories(dir);
  const fs::path good = writeDicom(dir / "good.dcm", DCM_PixelSpacing, "0.5\\0.5", true);
  // Cut in the middle of the pixel data.
  const auto size = fs::file_size(good);
  fs::copy_file(good, dir / "cut.dcm");
  fs::resize_file(dir / "cut.dcm", size - 10);
  try {
    (void)loadDicomSlice(dir / "cut.dcm");
    ADD_FAILURE() << "a truncated DICOM was read";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "cut.dcm").string()), std::string::npos) << e.what();
  }
  // A well-formed file whose pixel data is shorter than Rows × Columns.
  {
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile(good.c_str()).good());
    ff.getDataset()->putAndInsertUint16(DCM_Rows, 300);
    ASSERT_TRUE(ff.saveFile((dir / "short.dcm").c_str(), EXS_LittleEndianExplicit).good());
  }
  try {
    (void)loadDicomSlice(dir / "short.dcm");
    ADD_FAILURE() << "pixel data shorter than the image was read";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("shorter than Rows"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "text.dcm") << "not a DICOM file at all";
  try {
    (void)loadDicomSlice(dir / "text.dcm");
    ADD_FAILURE() << "a text file was read";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("not a readable DICOM file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(looksLikeDicom(dir / "text.dcm"));
  fs::remove_all(dir);
}

/// An 8-bit MONOCHROME2 slice of rows × columns × frames, its pixel data `pixels` bytes of
/// zeros, deflate-compressed (Deflated Explicit VR Little Endian).
fs::path writeDeflatedDicom(const fs::path& file, Uint16 rows, Uint16 columns, const char* frames,
                            std::size_t pixels) {
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.4", "MONOCHROME2", rows, columns, 8, 8, 0);
  if (frames) ds->putAndInsertString(DCM_NumberOfFrames, frames);
  const std::vector<Uint8> zeros(pixels, 0);
  ds->putAndInsertUint8Array(DCM_PixelData, zeros.data(), zeros.size());
  EXPECT_TRUE(ff.saveFile(file.c_str(), EXS_DeflatedLittleEndianExplicit).good());
  return file;
}

TEST(DicomSlice, AnImageBeyondThePixelLimitIsRefusedFromItsHeaderBeforeDecoding) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_dicom_huge";
  fs::create_directories(dir);
  auto refusal = [](const fs::path& f) {
    try {
      (void)loadDicomSlice(f);
    } catch (const ImageError& e) {
      return std::string(e.what());
    }
    return std::string("read");
  };
  // A real image one column beyond 8192 × 8192, compressed to a few hundred kB: refused with
  // its size (it was decoded into 9 bytes a pixel before). At the limit, it is read.
  const fs::path beyond =
      writeDeflatedDicom(dir / "beyond.dcm", 8192, 8193, nullptr, std::size_t{8192} * 8193);
  EXPECT_LT(fs::file_size(beyond), std::uintmax_t{2} << 20);
  EXPECT_NE(refusal(beyond).find(beyond.string() +
                                 ": 8193 × 8192 pixels, more than the 67108864 pixels (8192 × "
                                 "8192) NeedleLab reads"),
            std::string::npos)
      << refusal(beyond);
  // The 20000 × 20000 of the review, from the header alone (its pixel data is never reached),
  // and a multi-frame image whose frames together pass the limit.
  const fs::path huge = writeDeflatedDicom(dir / "huge.dcm", 20000, 20000, nullptr, 16);
  EXPECT_NE(refusal(huge).find("huge.dcm: 20000 × 20000 pixels, more than"), std::string::npos)
      << refusal(huge);
  const fs::path frames = writeDeflatedDicom(dir / "frames.dcm", 4096, 4096, "5", 16);
  EXPECT_NE(refusal(frames).find("frames.dcm: 4096 × 4096 pixels × 5 frames, more than"),
            std::string::npos)
      << refusal(frames);
  EXPECT_EQ(imageSizeProblem(8192, 8192), "");
  EXPECT_NE(imageSizeProblem(8192, 8193), "");
  EXPECT_NE(imageSizeProblem(std::int64_t{1} << 31, std::int64_t{1} << 31, std::int64_t{1} << 31),
            "");  // no overflow
  // A small deflated slice is read as before.
  const DicomSlice small = loadDicomSlice(writeDeflatedDicom(dir / "small.dcm", 3, 4, nullptr, 12));
  EXPECT_EQ(small.width, 4);
  EXPECT_EQ(small.height, 3);
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(BackgroundImage, APixelMapsToItsMmPositionAndTheFileIsRelativeToThePhantom) {
  BackgroundImage b{"slice.png", true, {{0.2, 0.3}}, {{-5.0, 12.0}}, 0.6};
  EXPECT_EQ(backgroundPixelToMm(b, 0, 0), (std::array<double, 2>{-5.0, 12.0}));
  const auto p = backgroundPixelToMm(b, 100, 40);  // 100 columns right, 40 rows down
  EXPECT_NEAR(p[0], 15.0, 1e-12);
  EXPECT_NEAR(p[1], 0.0, 1e-12);
  // Written relative to the file, read back absolute, equal.
  const fs::path dir = fs::temp_directory_path() / "needlelab_bg_test";
  fs::create_directories(dir / "images");
  Phantom ph = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  b.file = (dir / "images" / "slice.png").string();
  ph.background = b;
  savePhantom(ph, dir / "plan.json");
  std::ifstream in(dir / "plan.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"file\": \"images/slice.png\""), std::string::npos);
  EXPECT_EQ(loadPhantom(dir / "plan.json"), ph);
  // Bad fields are refused by name.
  auto refuse = [&](const std::string& background, const std::string& field) {
    nlohmann::json doc = nlohmann::json::parse(text);
    doc["background"] = nlohmann::json::parse(background);
    try {
      (void)parsePhantom(doc.dump(), "bad.json");
      ADD_FAILURE() << background;
    } catch (const PhantomError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refuse(R"({"file": "a.png", "pixel_spacing_mm": [0, 0.1]})", "background.pixel_spacing_mm[0]");
  refuse(R"({"file": "a.png", "opacity": 1.5})", "background.opacity");
  refuse(R"({"file": ""})", "background.file");
  refuse(R"({"file": "a.png", "origin_mm": [1]})", "background.origin_mm");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace needlelab
