// Drives the editor's document model as a user saving again and again, for the kill test
// (tests/cli/editor_kill.sh): opens MAP, then SAVES times moves every line by STEP metres east and
// saves, printing "saved K" after the K-th save has returned. No widgets.
//   editor_save_loop MAP SAVES STEP
#include "lanemap/editor/document.hpp"
#include "lanemap/map/error.hpp"

#include <QCoreApplication>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: editor_save_loop MAP SAVES STEP\n");
        return 2;
    }
    QCoreApplication app(argc, argv);
    try {
        lanemap::editor::Document doc(QString::fromLocal8Bit(argv[1]));
        const int saves = std::atoi(argv[2]);
        const double step = std::atof(argv[3]);
        std::vector<std::int64_t> ids;
        for (const auto& [id, line] : doc.lines()) ids.push_back(id);
        for (int k = 1; k <= saves; ++k) {
            // One undo step, as a move of the whole selection would be (one autosave journal write).
            doc.undo_stack().beginMacro("move all");
            for (const auto id : ids) doc.move_line(id, QPointF(step, 0.0));
            doc.undo_stack().endMacro();
            doc.save();
            std::printf("saved %d\n", k);
            std::fflush(stdout);
        }
    } catch (const lanemap::Error& e) {
        std::fprintf(stderr, "lanemap: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
